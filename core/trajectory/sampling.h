#pragma once
// Sampling a Trajectory at a controller's rate (125 Hz for UR CB3, 500 Hz for e-Series, any rate),
// for a subset of its joints: the base, each arm and each hand can be separate controllers with their
// own rates, all sampling one shared time law. Points are at t = k / rate, k = 0, 1, ..., plus the
// exact final point (the goal, zero velocity) at t = duration when that is not on the grid.

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/trajectory/trajectory.h"

namespace synergos::trajectory {

/// One timed setpoint. `time` is seconds from the trajectory's start (an execution adds its start
/// time on the server's clock).
struct TrajectoryPoint {
  double time = 0.0;
  Eigen::VectorXd position;
  Eigen::VectorXd velocity;
  Eigen::VectorXd acceleration;
};

/// What a controller receives: its joint names, in its order, and the timed points.
struct SampledTrajectory {
  std::vector<std::string> joint_names;
  std::vector<TrajectoryPoint> points;
};

/// Incremental sampling, for streaming batches to a controller. Holds a copy of the trajectory
/// (cheap: shared data); one sampler per stream, not shared between threads.
class TrajectorySampler {
 public:
  /// `joints` names the controller's joints in the controller's order; empty = every joint of the
  /// trajectory in its order.
  /// @throws InvalidArgument for a rate that is not finite and > 0 ("rate_hz") or a repeated joint,
  ///         NotFound naming a joint the trajectory does not have.
  TrajectorySampler(Trajectory trajectory, double rate_hz, const std::vector<std::string>& joints = {});

  const std::vector<std::string>& joint_names() const { return names_; }
  double rate_hz() const { return rate_; }
  /// Total number of points (>= 1).
  std::size_t size() const { return size_; }
  /// Index of the next point NextBatch() returns.
  std::size_t next_index() const { return next_; }
  bool done() const { return next_ >= size_; }

  /// Time of point `index` (< size()).
  double TimeAt(std::size_t index) const;
  /// Point `index` (< size()), evaluated on demand.
  TrajectoryPoint PointAt(std::size_t index) const;
  /// Appends up to `max_points` next points to `out` and returns how many were appended.
  std::size_t NextBatch(std::size_t max_points, std::vector<TrajectoryPoint>& out);
  /// Continues from point `index` (e.g. after a controller reconnects).
  void Seek(std::size_t index);

 private:
  void Fill(std::size_t index, TrajectoryPoint& point, std::size_t* hint) const;

  Trajectory trajectory_;
  double rate_;
  std::vector<std::string> names_;
  std::vector<Eigen::Index> columns_;  // trajectory joint of each controller joint
  std::size_t grid_points_ = 0;        // points on the k / rate grid
  std::size_t size_ = 0;
  std::size_t next_ = 0;
  std::size_t hint_ = 0;
  mutable Eigen::VectorXd q_, qd_, qdd_;
};

/// Every point of a trajectory for one controller.
SampledTrajectory Sample(const Trajectory& trajectory, double rate_hz, const std::vector<std::string>& joints = {});

}  // namespace synergos::trajectory
