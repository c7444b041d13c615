#pragma once
// Time parameterisation of joint paths (docs/trajectory.md). A path is a list of waypoints joined by
// straight lines in joint space; Parameterize() turns it into a Trajectory, a function of time whose
// joint velocities and accelerations stay within per-joint limits:
//
// - Profile::kTimeOptimal — Kunz & Stilman, "Time-optimal trajectory generation for path following
//   with bounded acceleration and velocity", RSS 2012: circular blends at the waypoints within a
//   maximum deviation, then phase-plane integration (forward at maximum path acceleration, backward at
//   minimum from switching points on the acceleration and velocity limit curves). Piecewise-constant
//   path acceleration: jerk is unbounded at the switches.
// - Profile::kJerkLimited — a rest-to-rest double-S (seven-phase, constant-jerk) profile on each
//   straight segment: jerk-limited, passes every waypoint exactly, stops at each of them. Time-optimal
//   among rest-to-rest motions along each straight segment, not along the whole path.
//
// A Trajectory is immutable and cheap to copy (its data is shared); any number of threads may
// evaluate it. Sample it at a controller's rate with TrajectorySampler (sampling.h) and check the
// samples with the validation gate (validate.h) before anything is sent.

#include <Eigen/Core>
#include <cstddef>
#include <memory>
#include <string>
#include <vector>

#include "core/robot/robot_model.h"

namespace synergos::trajectory {

/// One joint of a trajectory or of a controller: name, topology and limits. Units: rad or m, per
/// second, per second², per second³.
struct TrajectoryJoint {
  std::string name;
  /// Continuous joints (the base yaw) take the shorter way round between waypoints and are never
  /// checked against position limits.
  robot::Topology topology = robot::Topology::kBounded;
  double lower = 0.0;             ///< position limits of bounded joints
  double upper = 0.0;
  double max_velocity = 0.0;      ///< > 0
  double max_acceleration = 0.0;  ///< > 0
  /// > 0 for Profile::kJerkLimited; 0 = not limited (ignored by kTimeOptimal, not checked by the
  /// gate).
  double max_jerk = 0.0;
};

/// The joints named `names` of `model` with its limits. The robot description has no jerk limits:
/// max_jerk = jerk_per_acceleration · max_acceleration (unit 1/s; default 10, i.e. 0.1 s from zero
/// to full acceleration).
/// @throws NotFound naming an unknown joint, InvalidArgument for jerk_per_acceleration <= 0.
std::vector<TrajectoryJoint> JointsFromModel(const robot::RobotModel& model,
                                             const std::vector<std::string>& names,
                                             double jerk_per_acceleration = 10.0);
/// As JointsFromModel for the joints of a planning group, in group order.
/// @throws NotFound naming an unknown group.
std::vector<TrajectoryJoint> JointsOfGroup(const robot::RobotModel& model, const std::string& group,
                                           double jerk_per_acceleration = 10.0);

enum class Profile { kTimeOptimal, kJerkLimited };

struct TimeParameterizationParams {
  Profile profile = Profile::kTimeOptimal;
  /// Largest distance (Euclidean norm over the joints, rad/m) between the trajectory and a waypoint
  /// it blends past: the path-deviation tolerance. Every point of the trajectory is within this of the
  /// piecewise-linear path. kTimeOptimal only (kJerkLimited passes the waypoints). Default 1e-3,
  /// range (0, 0.1].
  double max_deviation = 1e-3;
  /// Factors applied to every joint's velocity, acceleration and jerk limit. Default 1, range (0, 1].
  /// Scaling velocity by k, acceleration by k² and jerk by k³ stretches the time by exactly 1/k.
  double velocity_scaling = 1.0;
  double acceleration_scaling = 1.0;
  double jerk_scaling = 1.0;
  /// Integration time step of the phase-plane integration, s. Straight segments are integrated in
  /// closed form whatever the step; on blends the step is also bounded by 0.01 rad of arc. Default
  /// 1e-3, range [1e-5, 0.01].
  double time_step = 1e-3;
};

/// Figures of one parameterisation, for tests, logs and benchmarks.
struct TrajectoryStats {
  int waypoints = 0;          ///< after removing repeated waypoints
  int blends = 0;             ///< circular blends (kTimeOptimal)
  int pieces = 0;             ///< rest-to-rest pieces (split at reversals; one per segment for kJerkLimited)
  std::size_t intervals = 0;  ///< constant-acceleration (or constant-jerk) intervals
  /// Global time stretch applied after integration: always 1 (the limits hold by construction,
  /// docs/trajectory.md); kept for existing readers.
  double limit_stretch = 1.0;
  /// kTimeOptimal: switching points found on the limit curves, summed over the pieces.
  int switching_points = 0;
  /// kTimeOptimal: switching points lowered by the local fallback (docs/trajectory.md), and the
  /// largest relative lowering of the path velocity² there (0 when none).
  int lowered_switching_points = 0;
  double max_lowering = 0.0;
};

class Trajectory {
 public:
  /// An empty trajectory (no joints, duration 0).
  Trajectory();

  const std::vector<TrajectoryJoint>& joints() const;
  std::vector<std::string> joint_names() const;
  int num_joints() const;
  Profile profile() const;
  /// Seconds from the first point to the last (0 for a single waypoint).
  double duration() const;
  const TrajectoryStats& stats() const;
  /// The first and the last waypoint (continuous joints unwrapped: the last may differ from the
  /// given one by multiples of 2π).
  const Eigen::VectorXd& start() const;
  const Eigen::VectorXd& goal() const;

  /// Position, velocity and acceleration at time `t` (clamped to [0, duration]); at and after the end
  /// the goal with zero velocity. Outputs are resized to num_joints(). `hint` (optional, start with 0)
  /// remembers where the last call was, so that calls with increasing t cost O(1) each.
  void Evaluate(double t, Eigen::VectorXd& position, Eigen::VectorXd& velocity,
                Eigen::VectorXd& acceleration, std::size_t* hint = nullptr) const;

  struct Impl;

 private:
  explicit Trajectory(std::shared_ptr<const Impl> impl);
  friend Trajectory Parameterize(const std::vector<Eigen::VectorXd>&, const std::vector<TrajectoryJoint>&,
                                 const TimeParameterizationParams&);
  std::shared_ptr<const Impl> impl_;
};

/// Parameterises the path through `waypoints` (each with one value per joint, in `joints` order).
/// Repeated waypoints are dropped; one waypoint gives a trajectory of duration 0. Continuous joints
/// are unwrapped so that each step takes the shorter way round.
/// @throws InvalidArgument naming the field: no waypoints, wrong sizes, non-finite values, a bounded
///         joint outside its position limits, non-positive or non-finite limits (max_jerk for
///         kJerkLimited), parameters out of range.
Trajectory Parameterize(const std::vector<Eigen::VectorXd>& waypoints,
                        const std::vector<TrajectoryJoint>& joints,
                        const TimeParameterizationParams& params = {});

}  // namespace synergos::trajectory
