#include "core/demo/generator_motion.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>

#include "core/common/error.h"

namespace synergos::demo {

double MinJerk(double tau) {
  const double s = std::clamp(tau, 0.0, 1.0);
  return s * s * s * (10.0 + s * (-15.0 + 6.0 * s));
}

namespace {

// Quintic coefficients for one axis from the end states (position, velocity, acceleration).
Eigen::Matrix<double, 1, 6> Quintic(double p0, double v0, double a0, double p1, double v1, double a1, double T) {
  const double h = p1 - p0, T2 = T * T, T3 = T2 * T, T4 = T3 * T, T5 = T4 * T;
  Eigen::Matrix<double, 1, 6> c;
  c << p0, v0, 0.5 * a0, (20 * h - (8 * v1 + 12 * v0) * T - (3 * a0 - a1) * T2) / (2 * T3),
      (-30 * h + (14 * v1 + 16 * v0) * T + (3 * a0 - 2 * a1) * T2) / (2 * T4),
      (12 * h - 6 * (v1 + v0) * T + (a1 - a0) * T2) / (2 * T5);
  return c;
}

double Jerk(const Eigen::Matrix<double, 1, 6>& c, double t) { return 6 * c[3] + 24 * c[4] * t + 60 * c[5] * t * t; }
double Snap(const Eigen::Matrix<double, 1, 6>& c, double t) { return 24 * c[4] + 120 * c[5] * t; }

}  // namespace

MinJerkPath::MinJerkPath(std::vector<Eigen::Vector3d> points, std::vector<double> times)
    : times_(std::move(times)), points_(std::move(points)) {
  if (points_.size() < 2 || points_.size() != times_.size()) {
    throw InvalidArgument("MinJerkPath", "expected at least 2 points with one time each, got " +
                                             std::to_string(points_.size()) + " points and " +
                                             std::to_string(times_.size()) + " times");
  }
  for (std::size_t i = 1; i < times_.size(); ++i) {
    if (!(times_[i] > times_[i - 1])) {
      throw InvalidArgument("MinJerkPath.times", "expected strictly increasing times, entry " + std::to_string(i) +
                                                     " is " + std::to_string(times_[i]));
    }
  }
  const int m = static_cast<int>(points_.size()) - 1;  // segments
  const int unknowns = 2 * (m - 1);                     // velocity and acceleration at via points
  // The optimum of the integral of squared jerk through fixed via points (Euler-Lagrange: x^(6)
  // = 0) is piecewise quintic with position, velocity, acceleration, jerk and snap continuous at
  // the via points. The via velocities and accelerations solve a linear system: residual(X) =
  // A X + B, built column by column (the matrix depends on the times only).
  Eigen::MatrixXd X = Eigen::MatrixXd::Zero(std::max(unknowns, 0), 3);
  auto residual = [&](const Eigen::MatrixXd& x, bool with_points) {
    Eigen::MatrixXd r(unknowns, 3);
    for (int axis = 0; axis < 3; ++axis) {
      auto state = [&](int knot, double& p, double& v, double& a) {
        p = with_points ? points_[knot][axis] : 0.0;
        v = a = 0.0;
        if (knot > 0 && knot < m) {
          v = x(2 * (knot - 1), axis);
          a = x(2 * (knot - 1) + 1, axis);
        }
      };
      for (int k = 1; k < m; ++k) {
        double p0, v0, a0, p1, v1, a1, p2, v2, a2;
        state(k - 1, p0, v0, a0);
        state(k, p1, v1, a1);
        state(k + 1, p2, v2, a2);
        const double T0 = times_[k] - times_[k - 1], T1 = times_[k + 1] - times_[k];
        const auto left = Quintic(p0, v0, a0, p1, v1, a1, T0);
        const auto right = Quintic(p1, v1, a1, p2, v2, a2, T1);
        r(2 * (k - 1), axis) = Jerk(left, T0) - Jerk(right, 0);
        r(2 * (k - 1) + 1, axis) = Snap(left, T0) - Snap(right, 0);
      }
    }
    return r;
  };
  if (unknowns > 0) {
    const Eigen::MatrixXd B = residual(Eigen::MatrixXd::Zero(unknowns, 3), true);
    Eigen::MatrixXd A(unknowns, unknowns);
    for (int j = 0; j < unknowns; ++j) {
      Eigen::MatrixXd e = Eigen::MatrixXd::Zero(unknowns, 3);
      e.row(j).setOnes();
      A.col(j) = residual(e, false).col(0);
    }
    X = A.partialPivLu().solve(-B);
  }
  for (int s = 0; s < m; ++s) {
    Segment seg;
    seg.t0 = times_[s];
    seg.duration = times_[s + 1] - times_[s];
    for (int axis = 0; axis < 3; ++axis) {
      double v0 = 0, a0 = 0, v1 = 0, a1 = 0;
      if (s > 0) {
        v0 = X(2 * (s - 1), axis);
        a0 = X(2 * (s - 1) + 1, axis);
      }
      if (s + 1 < m) {
        v1 = X(2 * s, axis);
        a1 = X(2 * s + 1, axis);
      }
      seg.c.row(axis) = Quintic(points_[s][axis], v0, a0, points_[s + 1][axis], v1, a1, seg.duration);
    }
    segments_.push_back(seg);
  }
}

Eigen::Vector3d MinJerkPath::Position(double t) const {
  if (t <= times_.front()) return points_.front();
  if (t >= times_.back()) return points_.back();
  std::size_t s = std::upper_bound(times_.begin(), times_.end(), t) - times_.begin() - 1;
  s = std::min(s, segments_.size() - 1);
  const Segment& seg = segments_[s];
  const double x = t - seg.t0;
  Eigen::Matrix<double, 6, 1> powers;
  powers << 1, x, x * x, x * x * x, x * x * x * x, x * x * x * x * x;
  return seg.c * powers;
}

Eigen::Quaterniond OrientationAt(const std::vector<OrientationKey>& keys, double t) {
  if (keys.empty()) return Eigen::Quaterniond::Identity();
  if (t <= keys.front().t) return keys.front().q;
  if (t >= keys.back().t) return keys.back().q;
  std::size_t i = 1;
  while (i < keys.size() && keys[i].t < t) ++i;
  const OrientationKey& a = keys[i - 1];
  const OrientationKey& b = keys[i];
  const double s = MinJerk((t - a.t) / (b.t - a.t));
  return a.q.slerp(s, b.q).normalized();  // Eigen's slerp takes the shorter arc
}

Eigen::VectorXd JointsAt(const std::vector<JointKey>& keys, double t) {
  if (t <= keys.front().t) return keys.front().q;
  if (t >= keys.back().t) return keys.back().q;
  std::size_t i = 1;
  while (i < keys.size() && keys[i].t < t) ++i;
  const JointKey& a = keys[i - 1];
  const JointKey& b = keys[i];
  const double s = MinJerk((t - a.t) / (b.t - a.t));
  return a.q + s * (b.q - a.q);
}

void WristTrajectory::MoveTo(double t0, double t1, const Eigen::Isometry3d& target,
                             const std::vector<Eigen::Vector3d>& via, const std::vector<double>& via_fraction,
                             const std::vector<const Eigen::Quaterniond*>& via_orientation) {
  if (!(t1 > t0) || t0 < end_time() - 1e-12) {
    throw InvalidArgument("WristTrajectory.MoveTo", "expected end_time() <= t0 < t1, got t0 " + std::to_string(t0) +
                                                        ", t1 " + std::to_string(t1) + ", end_time() " +
                                                        std::to_string(end_time()));
  }
  std::vector<Eigen::Vector3d> points = {current_.translation()};
  std::vector<double> times = {t0};
  std::vector<OrientationKey> keys = {{t0, Eigen::Quaterniond(current_.linear())}};
  for (std::size_t i = 0; i < via.size(); ++i) {
    const double t = t0 + via_fraction.at(i) * (t1 - t0);
    points.push_back(via[i]);
    times.push_back(t);
    if (i < via_orientation.size() && via_orientation[i] != nullptr) keys.push_back({t, *via_orientation[i]});
  }
  points.push_back(target.translation());
  times.push_back(t1);
  keys.push_back({t1, Eigen::Quaterniond(target.linear())});
  movements_.push_back({MinJerkPath(points, times), keys});
  current_ = target;
}

Eigen::Isometry3d WristTrajectory::At(double t) const {
  const WristMovement* last = nullptr;
  for (const WristMovement& m : movements_) {
    if (m.path.start_time() <= t) last = &m;
  }
  if (last == nullptr) return start_;
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = last->path.Position(t);
  pose.linear() = OrientationAt(last->orientation, t).toRotationMatrix();
  return pose;
}

}  // namespace synergos::demo
