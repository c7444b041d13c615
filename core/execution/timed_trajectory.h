#pragma once
// Interpolation of timed points (docs/execution.md, "Timed trajectories"): a client may give a
// trajectory that is already timed (positions and velocities at strictly increasing times); it is
// interpolated by cubic Hermite segments (position and velocity continuous, acceleration linear on
// each segment) and sampled at each controller's rate like a parameterised Trajectory. The same
// interpolation gives the position a controller should have at any time between two of its
// setpoints (deviation supervision, the commanded state at which a stop begins).

#include <Eigen/Core>
#include <cstddef>
#include <string>
#include <vector>

#include "core/trajectory/sampling.h"

namespace synergos::execution {

/// Cubic Hermite state between points a and b at time t (a.time <= t <= b.time). Accelerations of
/// the points are not used.
void HermiteState(const trajectory::TrajectoryPoint& a, const trajectory::TrajectoryPoint& b, double t,
                  Eigen::VectorXd& position, Eigen::VectorXd& velocity, Eigen::VectorXd& acceleration);

/// State of `points` (strictly increasing times) at time t: before the first point the first point at
/// rest, after the last the last at rest, in between HermiteState. `hint` (optional, start at 0)
/// makes calls with increasing t O(1).
void InterpolatePoints(const std::vector<trajectory::TrajectoryPoint>& points, double t,
                       Eigen::VectorXd& position, Eigen::VectorXd& velocity, Eigen::VectorXd& acceleration,
                       std::size_t* hint = nullptr);

/// A trajectory given as timed points, over named joints.
class TimedTrajectory {
 public:
  /// `points[i]` holds position and velocity (accelerations ignored) of every joint of `joint_names`.
  /// @throws InvalidArgument naming "trajectory.points[i]..." for sizes, non-finite values, a first
  ///         time other than 0 or times not strictly increasing; "trajectory.joint_names" for an
  ///         empty or repeated name; fewer than two points.
  TimedTrajectory(std::vector<std::string> joint_names, std::vector<trajectory::TrajectoryPoint> points);

  const std::vector<std::string>& joint_names() const { return names_; }
  double duration() const { return points_.back().time; }
  const std::vector<trajectory::TrajectoryPoint>& points() const { return points_; }

  /// Points at t = k / rate_hz and the exact last point, for the joints `joints` (in that order;
  /// empty = all). @throws InvalidArgument for the rate, NotFound naming an unknown joint.
  trajectory::SampledTrajectory Sample(double rate_hz, const std::vector<std::string>& joints = {}) const;

 private:
  std::vector<std::string> names_;
  std::vector<trajectory::TrajectoryPoint> points_;
};

}  // namespace synergos::execution
