#include "core/mapping/arm_points.h"

#include <algorithm>
#include <cmath>

#include "core/common/angles.h"

namespace synergos::mapping {

void ComputeRobotArmPoints(const Eigen::Isometry3d& world_from_arm_base, const ik::Vector6d& q,
                           const ik::Ur5Parameters& p, ArmPoints& points, Eigen::Isometry3d& flange) {
  const double d[6] = {p.d1, 0.0, 0.0, p.d4, p.d5, p.d6};
  const double a[6] = {0.0, p.a2, p.a3, 0.0, 0.0, 0.0};
  const double alpha[6] = {kPi / 2, 0.0, 0.0, kPi / 2, -kPi / 2, 0.0};
  Eigen::Isometry3d f[7];
  f[0] = world_from_arm_base;
  for (int i = 0; i < 6; ++i) f[i + 1] = f[i] * ik::DhTransform(q[i], d[i], a[i], alpha[i]);
  const Eigen::Vector3d z1 = f[1].linear().col(2);  // z1 = z2 = z3: the parallel axes
  const double mid = 0.5 * (kUpperArmTubeOffset + kForearmTubeOffset);
  points[0] = f[1].translation();
  points[1] = f[1].translation() + kUpperArmTubeOffset * z1;
  points[2] = f[2].translation() + kUpperArmTubeOffset * z1;
  points[3] = f[2].translation() + mid * z1;
  points[4] = f[2].translation() + kForearmTubeOffset * z1;
  points[5] = f[3].translation() + kForearmTubeOffset * z1;
  points[6] = f[4].translation();
  points[7] = f[5].translation();
  points[8] = f[6].translation();
  flange = f[6];
}

namespace {

std::array<double, kArmPoints> ComputeFractions(const ik::Ur5Parameters& p) {
  // Cumulative robot polyline lengths from the shoulder (segment 1) and from the elbow centre
  // (segment 2), in the order of ComputeRobotArmPoints.
  const double half = 0.5 * (kUpperArmTubeOffset - kForearmTubeOffset);
  const double s1[4] = {0.0, kUpperArmTubeOffset, kUpperArmTubeOffset + std::abs(p.a2),
                        kUpperArmTubeOffset + std::abs(p.a2) + half};
  double s2[6] = {0.0, half, half + std::abs(p.a3), 0.0, 0.0, 0.0};
  s2[3] = s2[2] + std::abs(p.d4 - kForearmTubeOffset);
  s2[4] = s2[3] + std::abs(p.d5);
  s2[5] = s2[4] + std::abs(p.d6);
  std::array<double, kArmPoints> f{};
  for (int j = 0; j < 4; ++j) f[j] = s1[j] / s1[3];
  for (int j = 1; j < 6; ++j) f[3 + j] = s2[j] / s2[5];
  return f;
}

}  // namespace

const std::array<double, kArmPoints>& HumanPointFractions(const ik::Ur5Parameters& p) {
  static const ik::Ur5Parameters defaults{};
  static const std::array<double, kArmPoints> cached = ComputeFractions(defaults);
  if (p.d1 == defaults.d1 && p.a2 == defaults.a2 && p.a3 == defaults.a3 && p.d4 == defaults.d4 &&
      p.d5 == defaults.d5 && p.d6 == defaults.d6) {
    return cached;
  }
  thread_local std::array<double, kArmPoints> other;
  other = ComputeFractions(p);
  return other;
}

void ComputeHumanArmPoints(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                           const Eigen::Vector3d& wrist, const std::array<double, kArmPoints>& f,
                           ArmPoints& points) {
  for (int j = 0; j <= kElbowPoint; ++j) points[j] = shoulder + f[j] * (elbow - shoulder);
  for (int j = kElbowPoint + 1; j < kArmPoints; ++j) points[j] = elbow + f[j] * (wrist - elbow);
}

double AnthropomorphicDissimilarity(const ArmPoints& robot, const ArmPoints& human,
                                    const PointWeights& w) {
  double a = 0.0;
  for (int j = 0; j < kArmPoints; ++j) a += w[j] * (human[j] - robot[j]).squaredNorm();
  return a;
}

double RotationAngle(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b) {
  const Eigen::Matrix3d r = r_a.transpose() * r_b;
  // atan2 form: accurate near 0 and π, unlike acos((tr − 1)/2).
  const Eigen::Vector3d v(r(2, 1) - r(1, 2), r(0, 2) - r(2, 0), r(1, 0) - r(0, 1));
  return std::atan2(0.5 * v.norm(), 0.5 * (r.trace() - 1.0));
}

double TrackingError(const Eigen::Vector3d& p_human, const Eigen::Matrix3d& r_human,
                     const Eigen::Vector3d& p_robot, const Eigen::Matrix3d& r_robot, double rho) {
  const double dp = (p_human - p_robot).squaredNorm();
  if (rho >= 1.0) return dp;
  const double theta = RotationAngle(r_robot, r_human);
  return rho * dp + (1.0 - rho) * 2.0 * theta * theta;
}

}  // namespace synergos::mapping
