#pragma once
// The stop of an execution (docs/execution.md, "Stopping"): from the commanded state (q0, v0) every
// joint decelerates at a constant rate and all joints reach rest at the same time T, so the robot
// moves along the tangent of its path at the stop's start and stays on that line. T is the smallest
// time for which no joint exceeds its acceleration limit:
//
//   T = max_j |v0_j| / (s · a_j),   a_j the joint's acceleration limit, s the scaling in (0, 1],
//   q_j(t) = q0_j + v0_j t − v0_j t² / (2T),   q̇_j(t) = v0_j (1 − t / T),   q̈_j = −v0_j / T.
//
// |q̇_j| only decreases, so the velocity limits hold when they held at the start. The stopping
// distance of joint j is |v0_j| T / 2. NOTE: position limits are not checked: the distance is at
// most v²/(2a) (0.16 rad for a UR5 joint at 3.15 rad/s and 31 rad/s²).

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/trajectory/sampling.h"
#include "core/trajectory/trajectory.h"

namespace synergos::execution {

struct StopProfile {
  double start_time = 0.0;  ///< clock of the caller (the server's), s
  double duration = 0.0;    ///< T, s (0 when already at rest)
  Eigen::VectorXd start_position;
  Eigen::VectorXd start_velocity;
  Eigen::VectorXd deceleration;  ///< v0_j / T (0 when T = 0)

  double end_time() const { return start_time + duration; }
  /// State at absolute time `t` (clamped to [start_time, end_time]; at rest after the end).
  void Evaluate(double t, Eigen::VectorXd& position, Eigen::VectorXd& velocity,
                Eigen::VectorXd& acceleration) const;
};

/// @throws InvalidArgument naming "position"/"velocity" (size, non-finite), "joints" (limits not
///         > 0) or "acceleration_scaling" (not in (0, 1]).
StopProfile MakeStopProfile(double start_time, const Eigen::VectorXd& position,
                            const Eigen::VectorXd& velocity,
                            const std::vector<trajectory::TrajectoryJoint>& joints,
                            double acceleration_scaling = 1.0);

/// Points of `stop` for a controller whose grid is origin + k / rate_hz (the execution's start on the
/// server's clock and the controller's rate): every grid time in [start_time, end_time] and the exact
/// end at rest when it is not on the grid. `columns` picks the controller's joints out of the stop's
/// (in the controller's order). Times are absolute (the stop's clock). At least one point.
std::vector<trajectory::TrajectoryPoint> SampleStop(const StopProfile& stop, double origin, double rate_hz,
                                                    const std::vector<Eigen::Index>& columns);

}  // namespace synergos::execution
