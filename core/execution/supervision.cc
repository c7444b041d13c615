#include "core/execution/supervision.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "core/common/error.h"
#include "core/execution/timed_trajectory.h"

namespace synergos::execution {

HeartbeatMonitor::HeartbeatMonitor(double timeout) : timeout_(timeout) {
  if (!(timeout > 0.0) || !std::isfinite(timeout)) {
    throw InvalidArgument("heartbeat_timeout_s",
                          "expected a finite timeout > 0, got " + std::to_string(timeout));
  }
}

void HeartbeatMonitor::Beat(double now) {
  last_ = now;
  has_beat_ = true;
}

double HeartbeatMonitor::Age(double now) const {
  return has_beat_ ? now - last_ : std::numeric_limits<double>::infinity();
}

Deviation MeasureDeviation(const std::vector<trajectory::TrajectoryPoint>& points,
                           const std::vector<trajectory::TrajectoryJoint>& joints, double t,
                           const Eigen::VectorXd& reported, std::size_t* hint) {
  const Eigen::Index n = static_cast<Eigen::Index>(joints.size());
  if (reported.size() != n) {
    throw InvalidArgument(
        "positions", "expected " + std::to_string(n) + " values, got " + std::to_string(reported.size()));
  }
  Deviation out;
  if (points.empty()) return out;
  Eigen::VectorXd q, qd, qdd;
  InterpolatePoints(points, t, q, qd, qdd, hint);
  for (Eigen::Index j = 0; j < n; ++j) {
    double d = reported[j] - q[j];
    if (joints[j].topology == robot::Topology::kContinuous) d = std::remainder(d, 2.0 * M_PI);
    d = std::abs(d);
    if (std::isnan(d)) d = std::numeric_limits<double>::infinity();  // NaN counts as the largest
    if (out.joint < 0 || d > out.value) {
      out.value = d;
      out.joint = j;
      out.expected = q[j];
      out.reported = reported[j];
    }
  }
  return out;
}

Deviation MeasurePathDeviation(const std::vector<trajectory::TrajectoryPoint>& points,
                               const std::vector<trajectory::TrajectoryJoint>& joints, double t,
                               double window, const Eigen::VectorXd& reported, std::size_t* hint,
                               double accept_below) {
  Deviation best = MeasureDeviation(points, joints, t, reported, hint);
  if (!(window > 0.0) || points.empty()) return best;  // NaN or non-positive: no window
  if (best.value <= accept_below) return best;         // within tolerance already
  window = std::min(window, kMaxDeviationWindow);
  const std::size_t start_hint = hint != nullptr ? *hint : 0;
  const auto at = [&](double tau) {
    std::size_t local = start_hint;
    return MeasureDeviation(points, joints, tau, reported, &local);
  };
  // A coarse scan of the window, then a golden-section refinement around its best sample (the
  // largest joint deviation is unimodal there for the smooth setpoint interpolation).
  constexpr int kSamples = 16;
  const double step = 2.0 * window / kSamples;
  double best_tau = t;
  for (int k = 0; k <= kSamples; ++k) {
    const double tau = t - window + step * k;
    const Deviation d = at(tau);
    if (d.value < best.value) {
      best = d;
      best_tau = tau;
    }
  }
  double a = std::max(t - window, best_tau - step), b = std::min(t + window, best_tau + step);
  constexpr double kInvPhi = 0.6180339887498949;
  double c = b - kInvPhi * (b - a), e = a + kInvPhi * (b - a);
  Deviation dc = at(c), de = at(e);
  for (int it = 0; it < 24; ++it) {
    if (dc.value < de.value) {
      b = e;
      e = c;
      de = dc;
      c = b - kInvPhi * (b - a);
      dc = at(c);
    } else {
      a = c;
      c = e;
      dc = de;
      e = a + kInvPhi * (b - a);
      de = at(e);
    }
  }
  if (dc.value < best.value) best = dc;
  if (de.value < best.value) best = de;
  return best;
}

std::optional<std::string> DeviationFault(const Deviation& deviation,
                                          const std::vector<trajectory::TrajectoryJoint>& joints, double t,
                                          double tolerance) {
  if (deviation.joint < 0 || deviation.value <= tolerance) return std::nullopt;
  const trajectory::TrajectoryJoint& joint = joints[static_cast<std::size_t>(deviation.joint)];
  char buf[320];
  std::snprintf(buf, sizeof buf,
                "joint '%s' deviates %.4g from the trajectory at t = %.3f s (expected %.6g, reported %.6g; "
                "path tolerance %.4g)",
                joint.name.c_str(), deviation.value, t, deviation.expected, deviation.reported, tolerance);
  return std::string(buf);
}

}  // namespace synergos::execution
