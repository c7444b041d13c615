#pragma once
// The validation gate: the last check of a sampled trajectory before any point of it is sent to a
// controller (docs/trajectory.md, "The validation gate"). It returns a report listing every kind of
// problem found (the first occurrence of each), each naming the point index, the joint and the limit;
// ThrowIfRefused() turns a refusal into the error classes of docs/errors.md.

#include <Eigen/Core>
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "core/collision/collision_checker.h"
#include "core/collision/collision_world.h"
#include "core/trajectory/sampling.h"
#include "core/trajectory/trajectory.h"

namespace synergos::trajectory {

enum class Check {
  kFinite,         ///< every time and value finite
  kJointNames,     ///< names and order as the controller expects, sizes of every point
  kTimes,          ///< strictly increasing times
  kPosition,       ///< bounded joints within [lower, upper]
  kVelocity,       ///< sampled velocities and first differences of positions
  kAcceleration,   ///< sampled accelerations and second divided differences of positions
  kJerk,           ///< (jerk-limited only) differences of sampled accelerations, third divided differences
  kStartState,     ///< first point within a tolerance of the controller's reported state
  kFinalVelocity,  ///< the last point at rest
  kCollision,      ///< dense re-check against the current scene version
};

/// "finite", "joint names", "times", "position", "velocity", "acceleration", "jerk", "start state",
/// "final velocity", "collision".
const char* CheckName(Check check);

struct Violation {
  Check check = Check::kFinite;
  long point = -1;     ///< index of the offending point; -1 when the problem is not tied to one
  std::string joint;   ///< the joint's name; empty when not tied to one joint
  double value = 0.0;  ///< the offending value (e.g. |velocity|)
  double limit = 0.0;  ///< the bound it broke, tolerance included
  std::string message; ///< names the check, the point (and its time), the joint, the value and the limit
};

struct ValidationReport {
  /// At most one violation per check (the first found), in Check order.
  std::vector<Violation> violations;
  /// Version of the scene the collision re-check ran against; 0 when there was none.
  std::uint64_t scene_version = 0;
  /// Robot states the collision re-check tested.
  std::size_t collision_states_checked = 0;

  bool ok() const { return violations.empty(); }
  /// Every message, joined by "; ".
  std::string Summary() const;
};

/// Allowances of the gate. Limits are the controller's TrajectoryJoint limits; a value passes when
/// |x| <= limit · (1 + limit_tolerance) + the rounding bound of its finite difference
/// (docs/trajectory.md).
struct ValidationParams {
  /// Relative allowance above velocity, acceleration and jerk limits for floating-point noise.
  /// Default 1e-6, range [0, 0.1].
  double limit_tolerance = 1e-6;
  /// Allowance on position limits, rad or m. Default 1e-9, range [0, 0.1].
  double position_tolerance = 1e-9;
  /// Largest |first point − controller state| of any joint, rad or m (continuous joints: the wrapped
  /// difference). Default 1e-3 (the path-deviation tolerance), range (0, 1].
  double start_tolerance = 1e-3;
  /// Largest |velocity| of any joint at the last point. Default 1e-9, range [0, 1].
  double final_velocity_tolerance = 1e-9;
  /// Check jerk (joints with max_jerk > 0): set for Profile::kJerkLimited only; the time-optimal
  /// profile has piecewise-constant acceleration, hence unbounded jerk. Default false.
  bool check_jerk = false;
};

/// The dense collision re-check of the gate.
struct CollisionRecheck {
  /// The collision world of the current scene version. Required.
  collision::CollisionWorldPtr world;
  /// A full robot state (RobotModel::num_variables()): the values of every variable the trajectory
  /// does not move. The trajectory's joints are overwritten point by point.
  Eigen::VectorXd full_state;
  /// Largest step between tested states: revolute and continuous coordinates (rad, > 0; default
  /// 0.01, half the planners' 0.02) and prismatic ones (m, > 0; default 0.005).
  double resolution_rad = 0.01;
  double resolution_m = 0.005;
  /// Re-check from this point on (the remaining path of a running execution). Default 0.
  std::size_t from_point = 0;
  /// Default the validation margin (collision_world.h).
  collision::Margin margin = collision::Margin::kValidation;
  /// Contacts that do not count (e.g. the fingers with a grasped object, as the plan allowed them);
  /// null: every contact counts. Resolved against `world`, which it must not outlive.
  const collision::AllowedCollisions* allowed = nullptr;
};

/// Checks `trajectory` for the controller whose joints (names, order and limits) are
/// `controller_joints` and whose reported state is `controller_state` (same order). Runs every check
/// of Check; the collision re-check only when `collision` is given and the trajectory is well formed.
/// @throws InvalidArgument for bad parameters or a `collision` without world or with a full_state of
///         the wrong size.
ValidationReport ValidateTrajectory(const SampledTrajectory& trajectory,
                                    const std::vector<TrajectoryJoint>& controller_joints,
                                    const Eigen::VectorXd& controller_state, const ValidationParams& params = {},
                                    const CollisionRecheck* collision = nullptr);

/// The collision re-check alone, for a trajectory whose joints are robot variables (e.g. all the
/// joints of a multi-controller execution at once). Tests every point from `from_point` and the
/// straight segments between them, stepping at most the resolution.
/// @returns the first collision found, or nothing.
/// @throws InvalidArgument as ValidateTrajectory; NotFound naming a joint the robot does not have.
std::optional<Violation> RecheckCollisions(const SampledTrajectory& trajectory, const CollisionRecheck& collision,
                                           std::size_t* states_checked = nullptr);

/// The re-check of a running execution after a scene update: the part of `trajectory` still to run
/// from `from_time` (seconds on the trajectory's time axis, as TrajectoryPoint::time) on, i.e. the
/// point in effect at that time (the last one at or before it, or the first) and every later one with
/// the straight segments between them, against the collision world of the scene snapshot in
/// `collision` (its from_point is ignored). When that snapshot's version equals
/// `validated_scene_version` (the version the trajectory was validated against) the scene has not
/// changed and nothing is re-checked: the report is ok with collision_states_checked 0. Otherwise a
/// collision is refused with a kCollision violation naming the point, its time, the scene and its
/// version and the bodies in contact; ThrowIfRefused maps it to FailedPrecondition. The report's
/// scene_version is the snapshot's version either way.
/// @throws InvalidArgument for a non-finite from_time ("from_time") and as RecheckCollisions.
ValidationReport RecheckRemainingPath(const SampledTrajectory& trajectory, double from_time,
                                      std::uint64_t validated_scene_version,
                                      const CollisionRecheck& collision);

/// Does nothing for a valid report. Otherwise throws InvalidArgument (field "trajectory") when any
/// violation is of a malformed trajectory (finite, joint names, times, limits, final velocity), and
/// FailedPrecondition when the trajectory is well formed but the state forbids it (start state,
/// collision); the message is Summary().
void ThrowIfRefused(const ValidationReport& report);

}  // namespace synergos::trajectory
