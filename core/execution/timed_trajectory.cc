#include "core/execution/timed_trajectory.h"

#include <algorithm>
#include <cmath>
#include <set>

#include "core/common/error.h"

namespace synergos::execution {

void HermiteState(const trajectory::TrajectoryPoint& a, const trajectory::TrajectoryPoint& b, double t,
                  Eigen::VectorXd& position, Eigen::VectorXd& velocity, Eigen::VectorXd& acceleration) {
  const double h = b.time - a.time;
  if (!(h > 0.0)) {
    position = b.position;
    velocity = b.velocity;
    acceleration.setZero(b.position.size());
    return;
  }
  const double s = std::clamp((t - a.time) / h, 0.0, 1.0);
  const double s2 = s * s, s3 = s2 * s;
  // Hermite basis and its first two derivatives with respect to s.
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  const double e00 = 12 * s - 6, e10 = 6 * s - 4, e01 = -12 * s + 6, e11 = 6 * s - 2;
  position = h00 * a.position + (h10 * h) * a.velocity + h01 * b.position + (h11 * h) * b.velocity;
  velocity = (d00 / h) * a.position + d10 * a.velocity + (d01 / h) * b.position + d11 * b.velocity;
  acceleration = (e00 / (h * h)) * a.position + (e10 / h) * a.velocity + (e01 / (h * h)) * b.position +
                 (e11 / h) * b.velocity;
}

void InterpolatePoints(const std::vector<trajectory::TrajectoryPoint>& points, double t,
                       Eigen::VectorXd& position, Eigen::VectorXd& velocity, Eigen::VectorXd& acceleration,
                       std::size_t* hint) {
  const std::size_t n = points.size();
  if (n == 0) {
    position.resize(0);
    velocity.resize(0);
    acceleration.resize(0);
    return;
  }
  if (t <= points.front().time || n == 1) {
    position = points.front().position;
    velocity.setZero(position.size());
    acceleration.setZero(position.size());
    if (n > 1 && t >= points.front().time) velocity = points.front().velocity;
    return;
  }
  if (t >= points.back().time) {
    position = points.back().position;
    velocity.setZero(position.size());
    acceleration.setZero(position.size());
    return;
  }
  // Segment i: points[i].time <= t < points[i + 1].time.
  std::size_t i = hint != nullptr ? std::min(*hint, n - 2) : 0;
  if (points[i].time > t) i = 0;
  if (i + 1 < n && points[i + 1].time <= t) {
    if (i + 2 < n && points[i + 2].time > t) {
      ++i;
    } else {
      const auto it =
          std::upper_bound(points.begin(), points.end(), t,
                           [](double v, const trajectory::TrajectoryPoint& p) { return v < p.time; });
      i = static_cast<std::size_t>(it - points.begin()) - 1;
    }
  }
  if (hint != nullptr) *hint = i;
  HermiteState(points[i], points[i + 1], t, position, velocity, acceleration);
}

TimedTrajectory::TimedTrajectory(std::vector<std::string> joint_names,
                                 std::vector<trajectory::TrajectoryPoint> points)
    : names_(std::move(joint_names)), points_(std::move(points)) {
  if (names_.empty()) throw InvalidArgument("trajectory.joint_names", "expected at least one joint name");
  std::set<std::string> seen;
  for (const std::string& name : names_) {
    if (name.empty()) throw InvalidArgument("trajectory.joint_names", "expected non-empty names");
    if (!seen.insert(name).second)
      throw InvalidArgument("trajectory.joint_names", "joint '" + name + "' is repeated");
  }
  if (points_.size() < 2) {
    throw InvalidArgument("trajectory.points", "a timed trajectory needs at least 2 points, got " +
                                                   std::to_string(points_.size()));
  }
  const Eigen::Index n = static_cast<Eigen::Index>(names_.size());
  for (std::size_t i = 0; i < points_.size(); ++i) {
    const std::string field = "trajectory.points[" + std::to_string(i) + "]";
    trajectory::TrajectoryPoint& p = points_[i];
    if (p.position.size() != n) {
      throw InvalidArgument(field + ".positions", "expected " + std::to_string(n) + " values, got " +
                                                      std::to_string(p.position.size()));
    }
    if (p.velocity.size() != n) {
      throw InvalidArgument(field + ".velocities", "expected " + std::to_string(n) + " values, got " +
                                                       std::to_string(p.velocity.size()));
    }
    if (!p.position.allFinite()) throw InvalidArgument(field + ".positions", "expected finite values");
    if (!p.velocity.allFinite()) throw InvalidArgument(field + ".velocities", "expected finite values");
    if (!std::isfinite(p.time)) throw InvalidArgument(field + ".time_from_start_s", "expected a finite time");
    if (i == 0 && p.time != 0.0) {
      throw InvalidArgument(field + ".time_from_start_s",
                            "expected 0 for the first point, got " + std::to_string(p.time));
    }
    if (i > 0 && !(p.time > points_[i - 1].time)) {
      throw InvalidArgument(field + ".time_from_start_s", "expected times strictly increasing, got " +
                                                              std::to_string(p.time) + " after " +
                                                              std::to_string(points_[i - 1].time));
    }
    p.acceleration.setZero(n);
  }
}

trajectory::SampledTrajectory TimedTrajectory::Sample(double rate_hz,
                                                      const std::vector<std::string>& joints) const {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw InvalidArgument("rate_hz", "expected a finite rate > 0, got " + std::to_string(rate_hz));
  }
  trajectory::SampledTrajectory out;
  out.joint_names = joints.empty() ? names_ : joints;
  std::vector<Eigen::Index> columns;
  for (const std::string& name : out.joint_names) {
    const auto it = std::find(names_.begin(), names_.end(), name);
    if (it == names_.end()) throw NotFound("joint '" + name + "' is not in the trajectory");
    columns.push_back(static_cast<Eigen::Index>(it - names_.begin()));
  }
  const double end = duration();
  const std::size_t grid = static_cast<std::size_t>(std::floor(end * rate_hz + 1e-9)) + 1;
  std::size_t hint = 0;
  Eigen::VectorXd q, qd, qdd;
  auto push = [&](double t, bool last) {
    if (last) {
      q = points_.back().position;
      qd = points_.back().velocity;
      qdd.setZero(q.size());
    } else {
      InterpolatePoints(points_, t, q, qd, qdd, &hint);
      if (t <= 0.0) qd = points_.front().velocity;
    }
    trajectory::TrajectoryPoint p;
    p.time = t;
    p.position.resize(static_cast<Eigen::Index>(columns.size()));
    p.velocity.resize(p.position.size());
    p.acceleration.resize(p.position.size());
    for (std::size_t c = 0; c < columns.size(); ++c) {
      const Eigen::Index i = static_cast<Eigen::Index>(c);
      p.position[i] = q[columns[c]];
      p.velocity[i] = qd[columns[c]];
      p.acceleration[i] = qdd[columns[c]];
    }
    out.points.push_back(std::move(p));
  };
  for (std::size_t k = 0; k < grid; ++k) {
    const double t = static_cast<double>(k) / rate_hz;
    const bool last = std::abs(t - end) <= 1e-9;
    push(last ? end : t, last);
  }
  if (out.points.back().time < end - 1e-9) push(end, true);
  return out;
}

}  // namespace synergos::execution
