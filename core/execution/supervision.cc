#include "core/execution/supervision.h"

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
