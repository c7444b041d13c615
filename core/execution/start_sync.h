#pragma once
// Start-time coordination of several controllers (docs/execution.md, "Clocks"). One execution has
// one start time on the server's clock; each controller's setpoints are times on its own clock,
// t_controller = t_server + offset, with offset = controller clock − server clock estimated by the
// controller from probe round trips (NTP's formula). Each controller samples the trajectory on its
// own grid start + k / rate, so all controllers begin at the same instant (within the clock
// estimates) whatever their rates.

#include <string>

namespace synergos::execution {

/// Limits of a start time (server clock): at least kMinStartLead and at most kMaxStartLead ahead.
inline constexpr double kMinStartLead = 0.05;
inline constexpr double kMaxStartLead = 60.0;
/// Start delay when the request gives neither a start time nor a delay, s.
inline constexpr double kDefaultStartDelay = 0.2;

/// The start on the server's clock at `now` for a request's `start_time_s` (absolute; 0 = unset)
/// and `start_delay_s` (relative; 0 = kDefaultStartDelay).
/// @throws InvalidArgument naming "start_time_s" or "start_delay_s" (non-finite, negative, outside
///         [now + kMinStartLead, now + kMaxStartLead], or both given).
double ResolveStartTime(double now, double start_time_s, double start_delay_s);

inline double ToControllerClock(double server_time, double offset) {
  return server_time + offset;
}
inline double ToServerClock(double controller_time, double offset) {
  return controller_time - offset;
}

/// NTP's estimate from one probe: t1 controller clock at send, t2 server clock at the echo, t3
/// controller clock at reception. offset = (t1 + t3) / 2 − t2, uncertainty (t3 − t1) / 2.
struct OffsetEstimate {
  double offset = 0.0;
  double round_trip = 0.0;
};
OffsetEstimate EstimateOffset(double t1, double t2, double t3);

/// Index of the first grid time origin + k / rate_hz at or after `t` (k >= 0).
long FirstGridIndexAtOrAfter(double origin, double rate_hz, double t);

}  // namespace synergos::execution
