#include "core/execution/stop_profile.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/error.h"

namespace synergos::execution {

void StopProfile::Evaluate(double t, Eigen::VectorXd& position, Eigen::VectorXd& velocity,
                           Eigen::VectorXd& acceleration) const {
  const Eigen::Index n = start_position.size();
  acceleration.setZero(n);
  if (duration <= 0.0) {
    position = start_position;
    velocity.setZero(n);
    return;
  }
  const double tau = std::clamp(t - start_time, 0.0, duration);
  position = start_position + start_velocity * tau - deceleration * (0.5 * tau * tau);
  if (tau >= duration) {
    velocity.setZero(n);
  } else {
    velocity = start_velocity - deceleration * tau;
    acceleration = -deceleration;
  }
}

StopProfile MakeStopProfile(double start_time, const Eigen::VectorXd& position,
                            const Eigen::VectorXd& velocity,
                            const std::vector<trajectory::TrajectoryJoint>& joints,
                            double acceleration_scaling) {
  const Eigen::Index n = static_cast<Eigen::Index>(joints.size());
  if (position.size() != n) {
    throw InvalidArgument(
        "position", "expected " + std::to_string(n) + " values, got " + std::to_string(position.size()));
  }
  if (velocity.size() != n) {
    throw InvalidArgument(
        "velocity", "expected " + std::to_string(n) + " values, got " + std::to_string(velocity.size()));
  }
  if (!position.allFinite()) throw InvalidArgument("position", "expected finite values");
  if (!velocity.allFinite()) throw InvalidArgument("velocity", "expected finite values");
  if (!(acceleration_scaling > 0.0 && acceleration_scaling <= 1.0)) {
    throw InvalidArgument("acceleration_scaling",
                          "expected a value in (0, 1], got " + std::to_string(acceleration_scaling));
  }
  StopProfile stop;
  stop.start_time = start_time;
  stop.start_position = position;
  stop.start_velocity = velocity;
  stop.deceleration.setZero(n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const double a = joints[j].max_acceleration * acceleration_scaling;
    if (!(a > 0.0) || !std::isfinite(a)) {
      throw InvalidArgument("joints", "joint '" + joints[j].name + "': expected max_acceleration > 0");
    }
    stop.duration = std::max(stop.duration, std::abs(velocity[j]) / a);
  }
  if (stop.duration > 0.0) stop.deceleration = velocity / stop.duration;
  return stop;
}

std::vector<trajectory::TrajectoryPoint> SampleStop(const StopProfile& stop, double origin, double rate_hz,
                                                    const std::vector<Eigen::Index>& columns) {
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) {
    throw InvalidArgument("rate_hz", "expected a finite rate > 0, got " + std::to_string(rate_hz));
  }
  std::vector<trajectory::TrajectoryPoint> points;
  Eigen::VectorXd q, qd, qdd;
  auto push = [&](double t) {
    stop.Evaluate(t, q, qd, qdd);
    trajectory::TrajectoryPoint p;
    p.time = t;
    p.position.resize(static_cast<Eigen::Index>(columns.size()));
    p.velocity.resize(p.position.size());
    p.acceleration.resize(p.position.size());
    for (std::size_t i = 0; i < columns.size(); ++i) {
      p.position[static_cast<Eigen::Index>(i)] = q[columns[i]];
      p.velocity[static_cast<Eigen::Index>(i)] = qd[columns[i]];
      p.acceleration[static_cast<Eigen::Index>(i)] = qdd[columns[i]];
    }
    points.push_back(std::move(p));
  };
  const double period = 1.0 / rate_hz;
  // First grid index at or after the start (1 ns of slack against rounding).
  long k = static_cast<long>(std::ceil((stop.start_time - origin) * rate_hz - 1e-9 * rate_hz));
  const double end = stop.end_time();
  for (;; ++k) {
    const double t = origin + static_cast<double>(k) * period;
    if (t > end + 1e-9) break;
    push(std::min(t, end));
  }
  if (points.empty() || points.back().time < end - 1e-9) push(end);
  return points;
}

}  // namespace synergos::execution
