#pragma once
// Supervision of a running execution (docs/execution.md, "Supervision"): the heartbeat (a controller
// must report its state at least every `timeout` seconds) and the deviation of a reported position
// from where the controller's setpoints say the joint should be at the report's time.

#include <Eigen/Core>
#include <cstddef>
#include <optional>
#include <string>
#include <vector>

#include "core/trajectory/sampling.h"
#include "core/trajectory/trajectory.h"

namespace synergos::execution {

/// Default heartbeat timeout, s (issue: "a lost heartbeat (> 200 ms)").
inline constexpr double kHeartbeatTimeout = 0.2;

class HeartbeatMonitor {
 public:
  /// @throws InvalidArgument ("heartbeat_timeout_s") unless timeout is finite and > 0.
  explicit HeartbeatMonitor(double timeout = kHeartbeatTimeout);
  /// A state arrived at `now` (server clock).
  void Beat(double now);
  bool has_beat() const { return has_beat_; }
  double last() const { return last_; }
  double timeout() const { return timeout_; }
  /// Seconds since the last beat (infinite before the first).
  double Age(double now) const;
  /// True when no beat came for more than the timeout (or none ever came).
  bool Expired(double now) const { return Age(now) > timeout_; }

 private:
  double timeout_;
  double last_ = 0.0;
  bool has_beat_ = false;
};

struct Deviation {
  double value = 0.0;  ///< largest |reported − expected| over the joints (wrapped for continuous joints)
  long joint = -1;     ///< index of that joint; -1 when there are no joints
  double expected = 0.0;
  double reported = 0.0;
};

/// Deviation of `reported` (positions in the controller's joint order) from the controller's
/// setpoints `points` (times relative to the same origin as `t`) interpolated at `t`.
/// @throws InvalidArgument ("positions") for a wrong size.
Deviation MeasureDeviation(const std::vector<trajectory::TrajectoryPoint>& points,
                           const std::vector<trajectory::TrajectoryJoint>& joints, double t,
                           const Eigen::VectorXd& reported, std::size_t* hint = nullptr);

/// Largest time window MeasurePathDeviation accepts, s: a clock uncertainty beyond it is not
/// allowed to hide a real deviation (a controller with a worse clock estimate should re-probe).
inline constexpr double kMaxDeviationWindow = 0.02;

/// The deviation of `reported` at `t` from the setpoints anywhere in [t − window, t + window]:
/// the smallest MeasureDeviation over the window (a 16-step scan refined by golden section).
/// The window is the uncertainty of the report's time on the server's clock (half the round trip of
/// the probe behind the controller's clock offset), clamped to [0, kMaxDeviationWindow]; with a
/// zero window this is MeasureDeviation at t. A controller that is on the path but whose clock is
/// estimated a few ms off is therefore not aborted, while one off the path still is. When the
/// deviation at t is at most `accept_below` (the caller's tolerance) the window is not searched:
/// the supervision loop pays for the search only for a state that would otherwise be a fault.
/// @throws InvalidArgument ("positions") for a wrong size.
Deviation MeasurePathDeviation(const std::vector<trajectory::TrajectoryPoint>& points,
                               const std::vector<trajectory::TrajectoryJoint>& joints, double t,
                               double window, const Eigen::VectorXd& reported, std::size_t* hint = nullptr,
                               double accept_below = 0.0);

/// The fault message of a deviation beyond `tolerance`, or nothing: "joint 'J' deviates D from the
/// trajectory at t = T s (expected E, reported R; path tolerance TOL)".
std::optional<std::string> DeviationFault(const Deviation& deviation,
                                          const std::vector<trajectory::TrajectoryJoint>& joints, double t,
                                          double tolerance);

}  // namespace synergos::execution
