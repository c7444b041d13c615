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

/// The fault message of a deviation beyond `tolerance`, or nothing: "joint 'J' deviates D from the
/// trajectory at t = T s (expected E, reported R; path tolerance TOL)".
std::optional<std::string> DeviationFault(const Deviation& deviation,
                                          const std::vector<trajectory::TrajectoryJoint>& joints, double t,
                                          double tolerance);

}  // namespace synergos::execution
