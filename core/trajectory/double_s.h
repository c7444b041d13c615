#pragma once
// The rest-to-rest double-S motion law of the jerk-limited profile: seven constant-jerk phases
// (jerk +J, 0, −J, cruise, −J, 0, +J) over a distance D with |v| <= V, |a| <= A, |j| <= J; the
// shortest such law for symmetric limits (Biagiotti & Melchiorri, "Trajectory Planning for Automatic
// Machines and Robots", 2008, Sec. 3.4, the case v0 = v1 = 0). Internal to core/trajectory; public
// for tests.

#include <array>

namespace synergos::trajectory {

struct DoubleS {
  double distance = 0.0;
  double duration = 0.0;
  double jerk_time = 0.0;          ///< Tj: length of each jerk phase
  double acceleration_time = 0.0;  ///< Ta: length of the acceleration part (three phases)
  double cruise_time = 0.0;        ///< Tv: length of the constant-velocity phase
  std::array<double, 8> phase_start{};  ///< phase_start[7] = duration
  std::array<double, 7> jerk{};
  std::array<double, 7> s0{}, v0{}, a0{};  ///< state at the start of each phase

  /// Position, velocity and acceleration at t (clamped to [0, duration]; the end is exact).
  void Evaluate(double t, double& s, double& v, double& a) const;
};

/// @pre distance >= 0 and V, A, J > 0.
DoubleS MakeDoubleS(double distance, double max_velocity, double max_acceleration, double max_jerk);

}  // namespace synergos::trajectory
