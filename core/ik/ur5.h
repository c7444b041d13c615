#pragma once
// Forward and closed-form inverse kinematics of one UR5 arm in Universal Robots' DH convention,
// from the arm base (DH frame 0) to the tool flange (DH frame 6). Derivation, singularity rules and
// tolerances: docs/ik.md.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/common/angles.h"

namespace synergos::ik {

using Vector6d = Eigen::Matrix<double, 6, 1>;

/// UR5 link lengths in metres. The convention is T_i = Rz(θ_i)·Tz(d_i)·Tx(a_i)·Rx(α_i) with
/// d = [d1, 0, 0, d4, d5, d6], a = [0, a2, a3, 0, 0, 0], α = [π/2, 0, 0, π/2, −π/2, 0]; the zeros and
/// the twists are the arm's structure (the closed form relies on them), the lengths are these fields.
/// Defaults: the UR5 as published by Universal Robots.
struct Ur5Parameters {
  double d1 = 0.089159;  ///< Base to shoulder, along z0 [m]; finite.
  double a2 = -0.425;    ///< Upper arm, along x2 [m]; finite, non-zero.
  double a3 = -0.39225;  ///< Forearm, along x3 [m]; finite, non-zero, |a3| != |a2|.
  double d4 = 0.10915;   ///< Shoulder-to-wrist offset, along z3 [m]; finite, > 0.
  double d5 = 0.09465;   ///< Wrist 1 to wrist 2, along z4 [m]; finite.
  double d6 = 0.0823;    ///< Wrist 3 to flange, along z5 [m]; finite.
};

/// One DH step, Rz(theta)·Tz(d)·Tx(a)·Rx(alpha), as its closed-form matrix.
Eigen::Isometry3d DhTransform(double theta, double d, double a, double alpha);

/// Pose of the flange (DH frame 6) in the arm base (DH frame 0): the product T_1 ··· T_6 of the
/// six DH steps. Allocation-free. @pre `q` and `parameters` finite (unchecked: the hot path).
Eigen::Isometry3d Ur5ForwardKinematics(const Vector6d& q, const Ur5Parameters& parameters = {});

struct Ur5IkOptions {
  Ur5Parameters parameters;
  /// Joint limits [rad]. Every returned configuration lies inside [lower, upper]. Default ±2π (the
  /// UR5's range). Each lower <= upper, finite, and upper − lower <= 4π (at most three 2π copies of
  /// a joint fit).
  Vector6d lower = Vector6d::Constant(-kTwoPi);
  Vector6d upper = Vector6d::Constant(kTwoPi);
  /// false: each base solution is returned once, as its 2π copy inside the limits nearest to its
  /// [−π, π) value (the value itself with the default limits).
  /// true: every combination of 2π copies of its joints that lies inside the limits.
  bool include_2pi_copies = false;
  /// Used only at a wrist singularity, where θ6 is free: θ6 = seed[5] (wrapped); 0 without a seed.
  std::optional<Vector6d> seed;
  /// |sin θ5| below which the wrist counts as singular (θ6 chosen by the rule above, θ5 snapped to
  /// 0 or −π). Dimensionless, (0, 1e-3]. Default 1e-10.
  double wrist_singular_threshold = 1e-10;
  /// |sin| of the shoulder angle φ or of θ3 below which the two shoulder (or elbow) branches are
  /// merged into one solution, flagged singular. A double root is only known to ~1e-8 in floating
  /// point, and merging costs a position error of about L·sin²/2 (below 1e-14 m at the default).
  /// Dimensionless, (0, 1e-3]. Default 1e-7.
  double branch_merge_threshold = 1e-7;
  /// How far an acos argument (shoulder d4/r, elbow cos θ3) may exceed 1 and still be clamped to 1
  /// instead of making the pose unreachable. Dimensionless, [0, 1e-3]. Default 1e-9 (the pose
  /// is then reproduced to about 1e-10 m).
  double boundary_tolerance = 1e-9;
  /// Largest accepted max|RᵀR − I| of the pose's rotation. (0, 1e-2]. Default 1e-6.
  double orthonormality_tolerance = 1e-6;
};

/// One configuration with the branch it came from and its singularity flags.
struct Ur5IkSolution {
  Vector6d q = Vector6d::Zero();
  /// Branch signs: shoulder = sign of the shoulder angle φ (θ1 = ψ + π/2 + shoulder·φ), wrist =
  /// sign of sin θ5, elbow = sign of sin θ3. A merged branch (singular) is reported as +1.
  int shoulder = 1;
  int wrist = 1;
  int elbow = 1;
  /// |sin θ5| < wrist_singular_threshold: axes 2, 3, 4 and 6 are parallel and the rotation fixes
  /// only θ2 + θ3 + θ4 + θ6 (θ5 = 0) or θ2 + θ3 + θ4 − θ6 (θ5 = −π). The solution is one member of a
  /// one-parameter family with free joint `free_joint` = 5 (θ6; θ2, θ3, θ4 follow it).
  bool wrist_singular = false;
  /// The wrist centre lies in the plane of axes 1 and 2 (its distance from z0 equals d4): the two
  /// shoulder branches coincide (a double root of θ1). The solution is isolated, not a family.
  bool shoulder_singular = false;
  /// Arm stretched (θ3 = 0) or folded (θ3 = −π): the two elbow branches coincide.
  bool elbow_singular = false;
  /// Index of the joint parameterising the solution's family, −1 for an isolated solution.
  int free_joint = -1;
};

enum class Ur5IkStatus {
  kSolved,         ///< At least one solution inside the limits.
  kUnreachable,    ///< No configuration reaches the pose.
  kOutsideLimits,  ///< The pose is reachable but no solution lies inside the limits.
};

const char* ToString(Ur5IkStatus status);

struct Ur5IkResult {
  Ur5IkStatus status = Ur5IkStatus::kUnreachable;
  std::vector<Ur5IkSolution> solutions;
  /// Distinct base solutions (angles in [−π, π)) found before the limits were applied; at most 8.
  int num_base_solutions = 0;
  /// The limits the solutions were computed for (NearestSolution keeps to them).
  Vector6d lower = Vector6d::Constant(-kTwoPi);
  Vector6d upper = Vector6d::Constant(kTwoPi);
};

/// All closed-form solutions for the flange pose `flange_in_base` (DH frame 6 in DH frame 0).
/// Allocates only the result's vector (once). Thread-safe (no shared state).
/// @throws InvalidArgument naming "pose" for a non-finite matrix, a bottom row other than
///   (0, 0, 0, 1), a rotation that is not orthonormal within options.orthonormality_tolerance or has
///   determinant −1; naming the "options.<field>" for invalid options.
Ur5IkResult SolveUr5Ik(const Eigen::Isometry3d& flange_in_base, const Ur5IkOptions& options = {});

/// The solution nearest to `seed`, each joint moved by a multiple of 2π to the copy nearest the seed
/// that stays inside result.lower/upper (joints are bounded, never wrapped beyond the limits).
/// Distance: sum over the six joints of the squared difference [rad²]. std::nullopt when the result
/// has no solution.
/// @throws InvalidArgument naming "seed" if it is not finite.
std::optional<Vector6d> NearestSolution(const Ur5IkResult& result, const Vector6d& seed);

}  // namespace synergos::ik
