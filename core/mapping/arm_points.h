#pragma once
// The terms of the arm mapping (thesis Section 3.1.4): the m = 9 points along a UR5 arm and their
// human equivalents (Eq 3.10), the anthropomorphic dissimilarity A_i (Eq 3.10) and the wrist
// tracking error E_i (Eq 3.9). The choice of points is documented in docs/mapping.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>

#include "core/ik/ur5.h"

namespace synergos::mapping {

/// m of Eq 3.10.
inline constexpr int kArmPoints = 9;
using ArmPoints = std::array<Eigen::Vector3d, kArmPoints>;
using PointWeights = std::array<double, kArmPoints>;

/// Which of the 9 points are the human's measured points: shoulder, elbow, wrist.
inline constexpr int kShoulderPoint = 0;
inline constexpr int kElbowPoint = 3;
inline constexpr int kWristPoint = 8;

/// Offsets of the real UR5 tubes along the parallel axes z1 = z2 = z3 (ur_description): the upper
/// arm tube runs 0.13585 m from the DH arm plane, the forearm tube 0.13585 − 0.1197 = 0.01615 m;
/// wrist 1 then adds 0.093 m to reach d4. The DH chain collapses them into d4; the points of
/// Eq 3.10 sit on the real tube lines.
inline constexpr double kUpperArmTubeOffset = 0.13585;
inline constexpr double kForearmTubeOffset = 0.01615;

/// The 9 robot points, in the frame of `world_from_arm_base` (DH frame 0 in the world), and the
/// flange pose (DH frame 6):
///   0 shoulder: pan axis ∩ lift axis (DH frame 1 origin)   [human shoulder]
///   1 lift axis ∩ upper-arm tube line
///   2 elbow axis ∩ upper-arm tube line
///   3 elbow centre: elbow axis, midway between the tube lines   [human elbow]
///   4 elbow axis ∩ forearm tube line
///   5 wrist-1 axis ∩ forearm tube line
///   6 wrist-1 axis ∩ wrist-2 axis (DH frame 4 origin)
///   7 wrist-2 axis ∩ wrist-3 axis (DH frame 5 origin)
///   8 flange centre (DH frame 6 origin)   [human wrist]
/// Allocation-free.
void ComputeRobotArmPoints(const Eigen::Isometry3d& world_from_arm_base, const ik::Vector6d& q,
                           const ik::Ur5Parameters& parameters, ArmPoints& points,
                           Eigen::Isometry3d& flange);

/// Position of each robot point along its human segment, as a fraction: points 0..3 on the
/// shoulder–elbow segment, points 3..8 on the elbow–wrist segment. The fractions are the robot's
/// cumulative polyline lengths over the segment's total, so that ||p_{j+1} − p_j|| / ||p^h_{j+1} −
/// p^h_j|| is the same for every j of one segment (Section 3.1.4).
const std::array<double, kArmPoints>& HumanPointFractions(const ik::Ur5Parameters& parameters);

/// The 9 human points p^h_j of Eq 3.10 from the (scaled) shoulder, elbow and wrist.
void ComputeHumanArmPoints(const Eigen::Vector3d& shoulder, const Eigen::Vector3d& elbow,
                           const Eigen::Vector3d& wrist, const std::array<double, kArmPoints>& fractions,
                           ArmPoints& points);

/// Eq 3.10: A_i = Σ_j ω_j ||p^h_j − p_j||² (m²).
double AnthropomorphicDissimilarity(const ArmPoints& robot, const ArmPoints& human,
                                    const PointWeights& weights);

/// Rotation angle of R_aᵀ R_b (rad, [0, π]).
double RotationAngle(const Eigen::Matrix3d& r_a, const Eigen::Matrix3d& r_b);

/// Eq 3.9: E_i = ρ ||p^h − p||² + (1 − ρ) ||ln(Rᵀ R^h)||_F². For a rotation by θ the logarithm is
/// the skew matrix of θ·axis, so ||ln(·)||_F² = 2θ². `rho` = 1 gives the position-only error.
double TrackingError(const Eigen::Vector3d& p_human, const Eigen::Matrix3d& r_human,
                     const Eigen::Vector3d& p_robot, const Eigen::Matrix3d& r_robot, double rho);

}  // namespace synergos::mapping
