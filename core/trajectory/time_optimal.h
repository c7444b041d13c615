#pragma once
// Phase-plane time parameterisation of one blended path (Kunz & Stilman 2012, Sec. IV-VI). Internal to
// core/trajectory; public for tests.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "core/trajectory/path.h"

namespace synergos::trajectory {

/// One constant-path-acceleration interval of a time-optimal profile, inside one path segment.
struct PhaseInterval {
  int segment = 0;
  double s0 = 0.0;    ///< path position at the start, local to the segment
  double sd0 = 0.0;   ///< path velocity at the start
  double sdd = 0.0;   ///< constant path acceleration
  double t0 = 0.0;    ///< start time within the profile
  double dt = 0.0;    ///< duration (> 0)
  double s1 = 0.0;    ///< path position at the end (local)
};

/// The time law s(t) of a blended path from rest to rest.
struct PhaseProfile {
  std::vector<PhaseInterval> intervals;
  double duration = 0.0;
  /// Always 1: the limits hold by construction, time is never stretched afterwards. Kept so that
  /// existing readers of the field keep working (see TrajectoryStats::limit_stretch).
  double stretch = 1.0;
  /// Switching points found on the limit curves (Kunz & Stilman Sec. VI-B).
  int switching_points = 0;
  /// Switching points (or points where a backward integration met the limit curve) whose path
  /// velocity was lowered so that the backward integration from them could meet the profile: the
  /// local fallback of docs/trajectory.md. 0 on almost every path.
  int lowered_switching_points = 0;
  /// Largest relative lowering of ṡ² applied by that fallback (0 when none).
  double max_lowering = 0.0;
  /// Integration steps attempted on blends (for benchmarks).
  std::size_t steps = 0;
};

/// Computes the time-optimal profile of `path` under |q̇_j| <= max_velocity_j and
/// |q̈_j| <= max_acceleration_j (both > 0). On blends the integration step is at most `time_step`
/// seconds and 0.01 rad of arc; straight segments are integrated in closed form. The limits hold at
/// every instant of the profile, not only at integration points (docs/trajectory.md).
/// @throws std::logic_error if the integration fails to make progress (a defect, never expected).
PhaseProfile ComputeTimeOptimalProfile(const BlendedPath& path, const Eigen::VectorXd& max_velocity,
                                       const Eigen::VectorXd& max_acceleration, double time_step);

/// Path position, velocity and acceleration of `interval` at `tau` seconds after its start.
inline void EvaluateInterval(const PhaseInterval& interval, double tau, double& s, double& sd, double& sdd) {
  s = interval.s0 + interval.sd0 * tau + 0.5 * interval.sdd * tau * tau;
  if (s > interval.s1) s = interval.s1;
  sd = interval.sd0 + interval.sdd * tau;
  if (sd < 0.0) sd = 0.0;
  sdd = interval.sdd;
}

}  // namespace synergos::trajectory
