#include "core/execution/start_sync.h"

#include <algorithm>
#include <cmath>

#include "core/common/error.h"

namespace synergos::execution {

double ResolveStartTime(double now, double start_time_s, double start_delay_s) {
  if (!std::isfinite(start_time_s) || start_time_s < 0.0) {
    throw InvalidArgument("start_time_s", "expected a finite time >= 0 on the server's clock, got " +
                                              std::to_string(start_time_s));
  }
  if (!std::isfinite(start_delay_s) || start_delay_s < 0.0) {
    throw InvalidArgument("start_delay_s",
                          "expected a finite delay >= 0, got " + std::to_string(start_delay_s));
  }
  if (start_time_s > 0.0 && start_delay_s > 0.0) {
    throw InvalidArgument("start_delay_s", "give either start_time_s or start_delay_s, not both");
  }
  if (start_time_s > 0.0) {
    if (start_time_s < now + kMinStartLead || start_time_s > now + kMaxStartLead) {
      throw InvalidArgument("start_time_s", "expected a time between " + std::to_string(kMinStartLead) +
                                                " and " + std::to_string(kMaxStartLead) +
                                                " s ahead of the server's clock (now " + std::to_string(now) +
                                                "), got " + std::to_string(start_time_s));
    }
    return start_time_s;
  }
  const double delay = start_delay_s > 0.0 ? start_delay_s : kDefaultStartDelay;
  if (delay < kMinStartLead || delay > kMaxStartLead) {
    throw InvalidArgument("start_delay_s", "expected a delay in [" + std::to_string(kMinStartLead) + ", " +
                                               std::to_string(kMaxStartLead) + "] s, got " +
                                               std::to_string(delay));
  }
  return now + delay;
}

OffsetEstimate EstimateOffset(double t1, double t2, double t3) {
  return OffsetEstimate{0.5 * (t1 + t3) - t2, t3 - t1};
}

long FirstGridIndexAtOrAfter(double origin, double rate_hz, double t) {
  const double k = std::ceil((t - origin) * rate_hz - 1e-6);
  return std::max(0L, static_cast<long>(k));
}

}  // namespace synergos::execution
