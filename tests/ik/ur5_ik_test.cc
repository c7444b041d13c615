#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <limits>
#include <new>
#include <random>
#include <string>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/ik/ur5.h"

// Counts heap allocations so that the allocation contract of SolveUr5Ik can be asserted.
// NOTE: once these replacements are inlined GCC takes `operator new` for the built-in one and warns
// about the matching free(); the pair is consistent (malloc/free).
#if defined(__GNUC__) && !defined(__clang__)
#pragma GCC diagnostic ignored "-Wmismatched-new-delete"
#endif
namespace {
std::atomic<long> g_allocations{0};
}  // namespace

void* operator new(std::size_t n) {
  g_allocations.fetch_add(1, std::memory_order_relaxed);
  if (void* p = std::malloc(n == 0 ? 1 : n)) return p;
  throw std::bad_alloc();
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}

namespace synergos::ik {
namespace {

const Ur5Parameters kUr5;

// Largest joint difference modulo 2π.
double WrappedDistance(const Vector6d& a, const Vector6d& b) {
  double m = 0.0;
  for (int j = 0; j < 6; ++j) m = std::max(m, std::abs(WrapToPi(a[j] - b[j])));
  return m;
}

struct PoseError {
  double position = 0.0;  // [m]
  double rotation = 0.0;  // max |R_a − R_b| element, about the angle for small errors
};

PoseError Compare(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  return {(a.translation() - b.translation()).norm(), (a.linear() - b.linear()).cwiseAbs().maxCoeff()};
}

// Worst pose error over the solutions.
PoseError WorstError(const Ur5IkResult& result, const Eigen::Isometry3d& pose) {
  PoseError worst;
  for (const auto& s : result.solutions) {
    const PoseError e = Compare(Ur5ForwardKinematics(s.q), pose);
    worst.position = std::max(worst.position, e.position);
    worst.rotation = std::max(worst.rotation, e.rotation);
  }
  return worst;
}

bool Contains(const Ur5IkResult& result, const Vector6d& q, double tolerance) {
  for (const auto& s : result.solutions) {
    if (WrappedDistance(s.q, q) < tolerance) return true;
  }
  return false;
}

// In-plane distance of the wrist centre from the plane of axes 1 and 2; zero at the shoulder
// singularity.
double ShoulderRadial(const Vector6d& q) {
  return kUr5.a2 * std::cos(q[1]) + kUr5.a3 * std::cos(q[1] + q[2]) + kUr5.d5 * std::sin(q[1] + q[2] + q[3]);
}

// Frame i's pose in the base, from the first i DH steps.
Eigen::Isometry3d Frame(const Vector6d& q, int i) {
  const double d[6] = {kUr5.d1, 0, 0, kUr5.d4, kUr5.d5, kUr5.d6};
  const double a[6] = {0, kUr5.a2, kUr5.a3, 0, 0, 0};
  const double alpha[6] = {kPi / 2, 0, 0, kPi / 2, -kPi / 2, 0};
  Eigen::Isometry3d t = Eigen::Isometry3d::Identity();
  for (int k = 0; k < i; ++k) t = t * DhTransform(q[k], d[k], a[k], alpha[k]);
  return t;
}

Vector6d Q(double a, double b, double c, double d, double e, double f) {
  Vector6d q;
  q << a, b, c, d, e, f;
  return q;
}

std::string ThrownMessage(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const InvalidArgument& e) {
    return e.what();
  }
  return "(nothing thrown)";
}

// ---- forward kinematics -------------------------------------------------------------------------

TEST(Ur5ForwardKinematics, DhStepIsTheProductRzTzTxRx) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-4.0, 4.0);
  for (int i = 0; i < 100; ++i) {
    const double theta = u(rng), d = u(rng) / 4, a = u(rng) / 4, alpha = u(rng);
    const Eigen::Isometry3d expected(Eigen::AngleAxisd(theta, Eigen::Vector3d::UnitZ()) *
                                     Eigen::Translation3d(0, 0, d) * Eigen::Translation3d(a, 0, 0) *
                                     Eigen::AngleAxisd(alpha, Eigen::Vector3d::UnitX()));
    EXPECT_LT((DhTransform(theta, d, a, alpha).matrix() - expected.matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

TEST(Ur5ForwardKinematics, ZeroConfigurationIsThePublishedPose) {
  const Eigen::Isometry3d t = Ur5ForwardKinematics(Vector6d::Zero());
  // All joints at zero: arm stretched along −x0, flange at (a2 + a3, −(d4 + d6), d1 − d5), R = Rx(π/2).
  EXPECT_NEAR(t.translation().x(), -0.81725, 1e-12);
  EXPECT_NEAR(t.translation().y(), -0.19145, 1e-12);
  EXPECT_NEAR(t.translation().z(), 0.089159 - 0.09465, 1e-12);
  Eigen::Matrix3d r;
  r << 1, 0, 0, 0, 0, -1, 0, 1, 0;
  EXPECT_LT((t.linear() - r).cwiseAbs().maxCoeff(), 1e-12);
}

TEST(Ur5ForwardKinematics, ProductOfTheSixStepsForRandomConfigurations) {
  std::mt19937_64 rng(12);
  std::uniform_real_distribution<double> u(-kTwoPi, kTwoPi);
  for (int i = 0; i < 100; ++i) {
    const Vector6d q = Q(u(rng), u(rng), u(rng), u(rng), u(rng), u(rng));
    EXPECT_LT((Ur5ForwardKinematics(q).matrix() - Frame(q, 6).matrix()).cwiseAbs().maxCoeff(), 1e-14);
  }
}

// ---- round trip ---------------------------------------------------------------------------------

TEST(SolveUr5Ik, RoundTripOnRandomConfigurationsAwayFromSingularities) {
  std::mt19937_64 rng(20240611);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  int accepted = 0, rejected = 0, generating_missing = 0;
  long total_solutions = 0;
  double worst_position = 0.0, worst_rotation = 0.0, worst_generating = 0.0;
  while (accepted < 10000) {
    const Vector6d q = Q(u(rng), u(rng), u(rng), u(rng), u(rng), u(rng));
    if (std::abs(std::sin(q[4])) < 1e-3 || std::abs(ShoulderRadial(q)) < 1e-3 ||
        std::abs(std::sin(q[2])) < 1e-3) {
      ++rejected;
      continue;
    }
    ++accepted;
    const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
    const Ur5IkResult result = SolveUr5Ik(pose);
    ASSERT_EQ(result.status, Ur5IkStatus::kSolved) << q.transpose();
    ASSERT_LE(result.solutions.size(), 8u);
    total_solutions += static_cast<long>(result.solutions.size());
    double nearest = 1e9;
    for (const auto& s : result.solutions) {
      for (int j = 0; j < 6; ++j) {
        ASSERT_GE(s.q[j], -kPi);
        ASSERT_LT(s.q[j], kPi);
      }
      EXPECT_FALSE(s.wrist_singular || s.shoulder_singular || s.elbow_singular) << q.transpose();
      EXPECT_EQ(s.free_joint, -1);
      const PoseError e = Compare(Ur5ForwardKinematics(s.q), pose);
      worst_position = std::max(worst_position, e.position);
      worst_rotation = std::max(worst_rotation, e.rotation);
      nearest = std::min(nearest, WrappedDistance(s.q, q));
    }
    worst_generating = std::max(worst_generating, nearest);
    if (nearest >= 1e-7) ++generating_missing;
  }
  EXPECT_LT(worst_position, 1e-8);
  EXPECT_LT(worst_rotation, 1e-8);
  EXPECT_EQ(generating_missing, 0);
  std::printf(
      "round trip: %d configurations (%d rejected near singularities), %ld solutions, worst position "
      "%.3g m, worst rotation %.3g, worst generating-configuration distance %.3g rad\n",
      accepted, rejected, total_solutions, worst_position, worst_rotation, worst_generating);
}

TEST(SolveUr5Ik, GenericPoseHasEightDistinctSolutions) {
  const Vector6d q = Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5);
  const Ur5IkResult result = SolveUr5Ik(Ur5ForwardKinematics(q));
  ASSERT_EQ(result.solutions.size(), 8u);
  EXPECT_EQ(result.num_base_solutions, 8);
  for (size_t i = 0; i < result.solutions.size(); ++i) {
    for (size_t k = i + 1; k < result.solutions.size(); ++k) {
      EXPECT_GT(WrappedDistance(result.solutions[i].q, result.solutions[k].q), 1e-3);
    }
  }
}

// ---- singular poses -----------------------------------------------------------------------------
// Tolerance at singular poses: 1e-9 m and 1e-9 (rotation element); observed errors are ~1e-15.

constexpr double kSingularTolerance = 1e-9;

void ExpectReproduces(const Ur5IkResult& result, const Eigen::Isometry3d& pose, double tolerance) {
  const PoseError e = WorstError(result, pose);
  EXPECT_LT(e.position, tolerance);
  EXPECT_LT(e.rotation, tolerance);
}

TEST(SolveUr5IkSingular, WristSingularAtThetaFiveZero) {
  const Vector6d q = Q(0.3, -1.0, 1.2, -0.5, 0.0, 0.7);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  const Ur5IkResult result = SolveUr5Ik(pose);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  // The singularity belongs to the generating shoulder branch (cos θ5 = z1·z6 depends on θ1): its
  // two wrist branches merge (2 elbow solutions); the other shoulder branch is regular (4).
  ASSERT_EQ(result.solutions.size(), 6u);
  int singular = 0;
  for (const auto& s : result.solutions) {
    if (!s.wrist_singular) {
      EXPECT_EQ(s.free_joint, -1);
      continue;
    }
    ++singular;
    EXPECT_EQ(s.free_joint, 5);
    EXPECT_EQ(s.q[4], 0.0);
    EXPECT_EQ(s.q[5], 0.0);  // No seed: θ6 = 0.
    EXPECT_NEAR(WrapToPi(s.q[0] - q[0]), 0.0, 1e-12);
  }
  EXPECT_EQ(singular, 2);
  ExpectReproduces(result, pose, kSingularTolerance);
}

TEST(SolveUr5IkSingular, WristSingularIsAFamilyInThetaSix) {
  const Vector6d q = Q(0.3, -1.0, 1.2, -0.5, 0.0, 0.7);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  Ur5IkOptions options;
  for (double t6 : {-3.0, -1.5, -0.2, 0.4, 0.7, 1.9, 3.1}) {
    options.seed = Q(0, 0, 0, 0, 0, t6);
    const Ur5IkResult result = SolveUr5Ik(pose, options);
    ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
    int singular = 0;
    for (const auto& s : result.solutions) {
      if (!s.wrist_singular) continue;
      ++singular;
      EXPECT_NEAR(s.q[5], t6, 1e-15);  // θ2, θ3, θ4 follow the chosen θ6.
    }
    EXPECT_EQ(singular, 2) << t6;
    ExpectReproduces(result, pose, kSingularTolerance);
    if (t6 == 0.7) {
      EXPECT_TRUE(Contains(result, q, 1e-9));
    }
  }
}

TEST(SolveUr5IkSingular, WristSingularUsesTheSeedsThetaSix) {
  const Vector6d q = Q(0.3, -1.0, 1.2, -0.5, 0.0, 0.7);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  Ur5IkOptions options;
  options.seed = q + Vector6d::Constant(0.01);
  const Ur5IkResult result = SolveUr5Ik(pose, options);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  int singular = 0;
  for (const auto& s : result.solutions) {
    if (!s.wrist_singular) continue;
    ++singular;
    EXPECT_DOUBLE_EQ(s.q[5], 0.71);
  }
  EXPECT_EQ(singular, 2);
  ExpectReproduces(result, pose, kSingularTolerance);
}

TEST(SolveUr5IkSingular, WristSingularAtThetaFivePi) {
  const Vector6d q = Q(-0.8, -1.9, -1.0, 0.6, kPi, -2.0);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  Ur5IkOptions options;
  options.seed = q;
  const Ur5IkResult result = SolveUr5Ik(pose, options);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  int singular = 0;
  for (const auto& s : result.solutions) {
    if (!s.wrist_singular) continue;
    ++singular;
    EXPECT_EQ(s.free_joint, 5);
    EXPECT_EQ(s.q[4], -kPi);  // π in [−π, π).
  }
  EXPECT_EQ(singular, 2);
  ExpectReproduces(result, pose, kSingularTolerance);
  // With the generating θ6 as seed, the generating configuration itself is returned.
  EXPECT_TRUE(Contains(result, q, 1e-9));
}

TEST(SolveUr5IkSingular, NearWristSingularityIsSolvedNormally) {
  const Vector6d q = Q(0.3, -1.0, 1.2, -0.5, 1e-7, 0.7);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  const Ur5IkResult result = SolveUr5Ik(pose);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  EXPECT_EQ(result.solutions.size(), 8u);
  for (const auto& s : result.solutions) EXPECT_FALSE(s.wrist_singular);
  ExpectReproduces(result, pose, 1e-8);
  EXPECT_TRUE(Contains(result, q, 1e-7));
}

TEST(SolveUr5IkSingular, BelowTheWristThresholdIsSnappedToTheSingularity) {
  // |sin θ5| = 5e-11 < 1e-10: θ5 snapped to 0 and θ6 chosen; the pose error is of the order of
  // the threshold.
  const Vector6d q = Q(0.3, -1.0, 1.2, -0.5, 5e-11, 0.7);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  const Ur5IkResult result = SolveUr5Ik(pose);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  int singular = 0;
  for (const auto& s : result.solutions) singular += s.wrist_singular ? 1 : 0;
  EXPECT_EQ(singular, 2);
  ExpectReproduces(result, pose, kSingularTolerance);
}

TEST(SolveUr5IkSingular, WristSingularFallsBackWhenTheChosenThetaSixIsOutOfReach) {
  // Arm stretched and wrist singular: θ6 = 0 turns wrist 1 about the wrist centre, for one of the
  // two signs of the generating θ6 beyond the arm's reach.
  int fallbacks = 0;
  for (double t6 : {1.0, -1.0}) {
    const Vector6d q = Q(0.3, -0.9, 0.0, 0.4, 0.0, t6);
    const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
    const Ur5IkResult result = SolveUr5Ik(pose);
    ASSERT_EQ(result.status, Ur5IkStatus::kSolved) << t6;
    for (const auto& s : result.solutions) {
      if (s.wrist_singular && s.q[5] != 0.0) ++fallbacks;
    }
    ExpectReproduces(result, pose, kSingularTolerance);
  }
  EXPECT_GT(fallbacks, 0);
}

Vector6d ShoulderSingularConfiguration(double radial) {
  // θ2 = −π/2 (upper arm along z0), θ3 = 0.1; θ4 puts the wrist centre `radial` off the plane of
  // axes 1 and 2.
  const double t2 = -kPi / 2, t3 = 0.1;
  const double s234 = (radial - kUr5.a2 * std::cos(t2) - kUr5.a3 * std::cos(t2 + t3)) / kUr5.d5;
  return Q(0.4, t2, t3, std::asin(s234) - t2 - t3, 0.8, 0.3);
}

TEST(SolveUr5IkSingular, ShoulderSingularMergesTheShoulderBranches) {
  const Vector6d q = ShoulderSingularConfiguration(0.0);
  ASSERT_LT(std::abs(ShoulderRadial(q)), 1e-15);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  // The wrist centre's distance from z0 equals d4.
  const Eigen::Vector3d p5 = pose.translation() - kUr5.d6 * pose.linear().col(2);
  EXPECT_NEAR(std::hypot(p5.x(), p5.y()), kUr5.d4, 1e-12);
  const Ur5IkResult result = SolveUr5Ik(pose);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  ASSERT_GE(result.solutions.size(), 1u);
  ASSERT_LE(result.solutions.size(), 4u);
  for (const auto& s : result.solutions) {
    EXPECT_TRUE(s.shoulder_singular);
    EXPECT_EQ(s.free_joint, -1);  // A double root of θ1, not a family.
    EXPECT_NEAR(WrapToPi(s.q[0] - q[0]), 0.0, 1e-9);
  }
  ExpectReproduces(result, pose, kSingularTolerance);
  EXPECT_TRUE(Contains(result, q, 1e-7));
}

TEST(SolveUr5IkSingular, NearShoulderSingularity) {
  {
    // 1e-10 m off: merged (sin φ ≈ 1e-9 < 1e-7), pose still reproduced.
    const Vector6d q = ShoulderSingularConfiguration(1e-10);
    const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
    const Ur5IkResult result = SolveUr5Ik(pose);
    ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
    for (const auto& s : result.solutions) EXPECT_TRUE(s.shoulder_singular);
    ExpectReproduces(result, pose, kSingularTolerance);
    EXPECT_TRUE(Contains(result, q, 1e-7));
  }
  {
    // 1e-5 m off: two distinct shoulder branches, not flagged.
    const Vector6d q = ShoulderSingularConfiguration(1e-5);
    const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
    const Ur5IkResult result = SolveUr5Ik(pose);
    ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
    bool both = false, plus = false, minus = false;
    for (const auto& s : result.solutions) {
      EXPECT_FALSE(s.shoulder_singular);
      plus = plus || s.shoulder == 1;
      minus = minus || s.shoulder == -1;
    }
    both = plus && minus;
    EXPECT_TRUE(both);
    ExpectReproduces(result, pose, 1e-8);
    EXPECT_TRUE(Contains(result, q, 1e-6));
  }
}

TEST(SolveUr5IkSingular, WristCentreOnTheBaseAxisIsUnreachable) {
  // z1·p5 = d4 for every configuration, so the wrist centre is never closer than d4 to z0.
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  pose.translation() = Eigen::Vector3d(0, 0, 0.5) + kUr5.d6 * pose.linear().col(2);
  const Ur5IkResult result = SolveUr5Ik(pose);
  EXPECT_EQ(result.status, Ur5IkStatus::kUnreachable);
  EXPECT_TRUE(result.solutions.empty());
  EXPECT_EQ(result.num_base_solutions, 0);
}

TEST(SolveUr5IkSingular, ArmStretched) {
  const Vector6d q = Q(0.2, -0.8, 0.0, 0.4, 1.1, -0.3);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  const Ur5IkResult result = SolveUr5Ik(pose);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  int stretched = 0;
  for (const auto& s : result.solutions) {
    if (s.elbow_singular) {
      ++stretched;
      EXPECT_EQ(s.q[2], 0.0);
    }
  }
  EXPECT_GE(stretched, 1);
  ExpectReproduces(result, pose, kSingularTolerance);
  EXPECT_TRUE(Contains(result, q, 1e-7));
}

TEST(SolveUr5IkSingular, ArmStretchedSlightlyBeyondReachIsClamped) {
  const Vector6d q = Q(0.2, -0.8, 0.0, 0.4, 1.1, -0.3);
  // Move the whole pose along the stretched arm (shoulder to wrist 1), which keeps θ1.
  const Eigen::Vector3d along = (Frame(q, 4).translation() - Frame(q, 1).translation()).normalized();
  {
    Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
    pose.translation() += 1e-11 * along;  // cos θ3 exceeds 1 by ~5e-11 < boundary_tolerance.
    const Ur5IkResult result = SolveUr5Ik(pose);
    ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
    EXPECT_TRUE(Contains(result, q, 1e-7));
    ExpectReproduces(result, pose, 1e-10);
  }
  {
    Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
    pose.translation() += 1e-6 * along;  // Beyond the tolerance: that branch is out of reach.
    const Ur5IkResult result = SolveUr5Ik(pose);
    EXPECT_FALSE(Contains(result, q, 1e-3));
    ExpectReproduces(result, pose, 1e-8);
  }
}

// ---- 2π copies ----------------------------------------------------------------------------------

// With the default ±2π limits, a value v in [−π, π) has the copies v, v + 2π (if v <= 0) and
// v − 2π (if v >= 0): two, or three for v = 0.
long ExpectedCopies(const Ur5IkResult& base) {
  long total = 0;
  for (const auto& s : base.solutions) {
    long n = 1;
    for (int j = 0; j < 6; ++j) n *= s.q[j] == 0.0 ? 3 : 2;
    total += n;
  }
  return total;
}

void ExpectAllInsideLimitsAndReproduce(const Ur5IkResult& result, const Eigen::Isometry3d& pose,
                                       const Ur5IkOptions& options, double tolerance) {
  for (const auto& s : result.solutions) {
    for (int j = 0; j < 6; ++j) {
      ASSERT_GE(s.q[j], options.lower[j]);
      ASSERT_LE(s.q[j], options.upper[j]);
    }
  }
  ExpectReproduces(result, pose, tolerance);
}

TEST(SolveUr5IkCopies, GenericPoseHas512CopiesWithinTwoPiLimits) {
  const Vector6d q = Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  Ur5IkOptions options;
  options.include_2pi_copies = true;
  const Ur5IkResult result = SolveUr5Ik(pose, options);
  // 8 base solutions, none with a joint exactly 0: 8 · 2^6.
  EXPECT_EQ(result.solutions.size(), 512u);
  EXPECT_EQ(static_cast<long>(result.solutions.size()), ExpectedCopies(SolveUr5Ik(pose)));
  ExpectAllInsideLimitsAndReproduce(result, pose, options, 1e-8);
  for (size_t i = 0; i < result.solutions.size(); ++i) {
    for (size_t k = i + 1; k < result.solutions.size(); ++k) {
      ASSERT_GT((result.solutions[i].q - result.solutions[k].q).cwiseAbs().maxCoeff(), 1e-3);
    }
  }
}

TEST(SolveUr5IkCopies, WristSingularPoseWithZeroJointsHasThreeCopiesOfThem) {
  const Vector6d q = Q(0.3, -1.0, 1.2, -0.5, 0.0, 0.7);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  Ur5IkOptions options;
  options.include_2pi_copies = true;
  const Ur5IkResult result = SolveUr5Ik(pose, options);
  // 2 wrist-singular base solutions with θ5 = θ6 = 0 exactly (2 · 3² · 2⁴ = 288) and 4 regular
  // ones without a zero joint (4 · 2⁶ = 256).
  EXPECT_EQ(result.solutions.size(), 544u);
  EXPECT_EQ(static_cast<long>(result.solutions.size()), ExpectedCopies(SolveUr5Ik(pose)));
  ExpectAllInsideLimitsAndReproduce(result, pose, options, kSingularTolerance);
}

TEST(SolveUr5IkCopies, NarrowLimitsLeaveCopiesOfTheFirstJointOnly) {
  const Vector6d q = Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  Ur5IkOptions options;
  options.include_2pi_copies = true;
  options.lower = Vector6d::Constant(-kPi);
  options.upper = Vector6d::Constant(kPi);
  options.lower[0] = -kTwoPi;
  options.upper[0] = kTwoPi;
  const Ur5IkResult result = SolveUr5Ik(pose, options);
  EXPECT_EQ(result.solutions.size(), 16u);
  ExpectAllInsideLimitsAndReproduce(result, pose, options, 1e-8);
}

TEST(SolveUr5IkCopies, WithoutCopiesABaseSolutionOutsideTheLimitsIsShifted) {
  const Vector6d q = Q(-0.3, -1.1, 1.4, -0.7, 1.2, 0.5);
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(q);
  Ur5IkOptions options;
  options.lower[0] = 0.0;  // θ1 in [0, 2π]: −0.3 becomes 2π − 0.3.
  const Ur5IkResult result = SolveUr5Ik(pose, options);
  ASSERT_EQ(result.status, Ur5IkStatus::kSolved);
  EXPECT_EQ(result.solutions.size(), 8u);
  Vector6d shifted = q;
  shifted[0] += kTwoPi;
  bool found = false;
  for (const auto& s : result.solutions) found = found || (s.q - shifted).cwiseAbs().maxCoeff() < 1e-7;
  EXPECT_TRUE(found);
  ExpectAllInsideLimitsAndReproduce(result, pose, options, 1e-8);
}

TEST(SolveUr5IkCopies, NoSolutionInsideTheLimits) {
  const Vector6d q = Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5);
  Ur5IkOptions options;
  options.lower[2] = 3.2;  // θ3 in [3.2, 3.3] (and its copies at −3.08..−2.98): not ±1.4.
  options.upper[2] = 3.3;
  const Ur5IkResult result = SolveUr5Ik(Ur5ForwardKinematics(q), options);
  EXPECT_EQ(result.status, Ur5IkStatus::kOutsideLimits);
  EXPECT_TRUE(result.solutions.empty());
  EXPECT_EQ(result.num_base_solutions, 8);
}

// ---- nearest solution ---------------------------------------------------------------------------

TEST(NearestSolution, PicksTheGeneratingConfiguration) {
  std::mt19937_64 rng(31);
  std::uniform_real_distribution<double> u(-kPi, kPi);
  std::normal_distribution<double> noise(0.0, 1e-2);
  int checked = 0;
  while (checked < 200) {
    const Vector6d q = Q(u(rng), u(rng), u(rng), u(rng), u(rng), u(rng));
    if (std::abs(std::sin(q[4])) < 0.1 || std::abs(ShoulderRadial(q)) < 0.05 ||
        std::abs(std::sin(q[2])) < 0.1)
      continue;
    ++checked;
    const Ur5IkResult result = SolveUr5Ik(Ur5ForwardKinematics(q));
    Vector6d seed = q;
    for (int j = 0; j < 6; ++j) seed[j] += noise(rng);
    const std::optional<Vector6d> nearest = NearestSolution(result, seed);
    ASSERT_TRUE(nearest.has_value());
    EXPECT_LT((*nearest - q).cwiseAbs().maxCoeff(), 1e-7) << q.transpose();
  }
}

TEST(NearestSolution, MovesJointsToTheTwoPiCopyNearTheSeed) {
  const Vector6d q = Q(-0.3, -1.1, 1.4, -0.7, 1.2, 0.5);
  const Ur5IkResult result = SolveUr5Ik(Ur5ForwardKinematics(q));
  Vector6d expected = q;
  expected[0] += kTwoPi;  // −0.3 + 2π = 5.98 <= 2π.
  expected[5] -= kTwoPi;  // 0.5 − 2π = −5.78 >= −2π.
  const std::optional<Vector6d> nearest = NearestSolution(result, expected + Vector6d::Constant(0.01));
  ASSERT_TRUE(nearest.has_value());
  EXPECT_LT((*nearest - expected).cwiseAbs().maxCoeff(), 1e-7);
  // Never beyond the limits: a seed at 3π for joint 1 still gets a copy inside ±2π.
  Vector6d far_seed = q;
  far_seed[0] = 3 * kPi;
  const std::optional<Vector6d> bounded = NearestSolution(result, far_seed);
  ASSERT_TRUE(bounded.has_value());
  EXPECT_LE((*bounded)[0], kTwoPi);
}

TEST(NearestSolution, EmptyResultGivesNothing) {
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(5, 0, 0);
  EXPECT_FALSE(NearestSolution(SolveUr5Ik(far), Vector6d::Zero()).has_value());
}

TEST(NearestSolution, RejectsANonFiniteSeed) {
  const Ur5IkResult result = SolveUr5Ik(Ur5ForwardKinematics(Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5)));
  Vector6d seed = Vector6d::Zero();
  seed[3] = std::nan("");
  const std::string message = ThrownMessage([&] { NearestSolution(result, seed); });
  EXPECT_NE(message.find("seed: expected finite values, element 3 is nan"), std::string::npos) << message;
}

// ---- errors and unreachable poses ---------------------------------------------------------------

TEST(SolveUr5IkErrors, NanInThePose) {
  Eigen::Isometry3d pose = Ur5ForwardKinematics(Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5));
  pose.translation().y() = std::nan("");
  const std::string message = ThrownMessage([&] { SolveUr5Ik(pose); });
  EXPECT_NE(message.find("pose: expected finite values, element (1, 3) is nan"), std::string::npos)
      << message;
  pose = Ur5ForwardKinematics(Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5));
  pose.linear()(2, 0) = std::numeric_limits<double>::infinity();
  EXPECT_NE(
      ThrownMessage([&] { SolveUr5Ik(pose); }).find("pose: expected finite values, element (2, 0) is inf"),
      std::string::npos);
}

TEST(SolveUr5IkErrors, NonOrthonormalRotation) {
  Eigen::Isometry3d pose = Ur5ForwardKinematics(Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5));
  pose.linear() *= 1.01;
  const std::string message = ThrownMessage([&] { SolveUr5Ik(pose); });
  EXPECT_NE(
      message.find(
          "pose: expected an orthonormal rotation (max |R^T R - I| <= 1e-06), got max |R^T R - I| = 0.0201"),
      std::string::npos)
      << message;
  // Within the tolerance: accepted.
  pose = Ur5ForwardKinematics(Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5));
  pose.linear() *= 1.0 + 1e-8;
  EXPECT_EQ(SolveUr5Ik(pose).status, Ur5IkStatus::kSolved);
}

TEST(SolveUr5IkErrors, ReflectionAndBadBottomRow) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(0.3, 0.3, 0.3);
  pose.linear()(2, 2) = -1.0;
  EXPECT_NE(ThrownMessage([&] {
              SolveUr5Ik(pose);
            }).find("pose: expected a proper rotation (det R = +1), got det R = -1"),
            std::string::npos);
  pose = Eigen::Isometry3d::Identity();
  pose.matrix()(3, 0) = 0.5;
  EXPECT_NE(ThrownMessage([&] {
              SolveUr5Ik(pose);
            }).find("pose: expected the bottom row (0, 0, 0, 1), got (0.5, 0, 0, 1)"),
            std::string::npos);
}

TEST(SolveUr5IkErrors, InvalidOptions) {
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5));
  Ur5IkOptions options;
  options.lower[2] = 1.0;
  options.upper[2] = 0.5;
  EXPECT_NE(ThrownMessage([&] {
              SolveUr5Ik(pose, options);
            }).find("options.lower[2]: expected lower <= upper, got lower 1 > upper 0.5"),
            std::string::npos);
  options = Ur5IkOptions();
  options.upper[4] = 20.0;
  EXPECT_NE(ThrownMessage([&] {
              SolveUr5Ik(pose, options);
            }).find("options.upper[4]: expected upper - lower <= 4 pi"),
            std::string::npos);
  options = Ur5IkOptions();
  options.seed = Vector6d::Zero();
  (*options.seed)[5] = std::nan("");
  EXPECT_NE(ThrownMessage([&] {
              SolveUr5Ik(pose, options);
            }).find("options.seed: expected finite values, element 5 is nan"),
            std::string::npos);
  options = Ur5IkOptions();
  options.parameters.d4 = 0.0;
  EXPECT_NE(ThrownMessage([&] {
              SolveUr5Ik(pose, options);
            }).find("options.parameters.d4: expected a length > 0, got 0"),
            std::string::npos);
  options = Ur5IkOptions();
  options.wrist_singular_threshold = 0.0;
  EXPECT_NE(ThrownMessage([&] {
              SolveUr5Ik(pose, options);
            }).find("options.wrist_singular_threshold: expected a value in (0, 0.001], got 0"),
            std::string::npos);
}

TEST(SolveUr5Ik, FarPoseIsUnreachable) {
  Eigen::Isometry3d pose = Eigen::Isometry3d::Identity();
  pose.translation() = Eigen::Vector3d(2.0, 1.0, 0.5);
  const Ur5IkResult result = SolveUr5Ik(pose);
  EXPECT_EQ(result.status, Ur5IkStatus::kUnreachable);
  EXPECT_STREQ(ToString(result.status), "unreachable");
  EXPECT_TRUE(result.solutions.empty());
}

TEST(SolveUr5Ik, AllocatesOnlyTheResultVector) {
  const Eigen::Isometry3d pose = Ur5ForwardKinematics(Q(0.3, -1.1, 1.4, -0.7, 1.2, 0.5));
  Ur5IkOptions with_copies;
  with_copies.include_2pi_copies = true;
  with_copies.seed = Vector6d::Zero();
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(2.0, 1.0, 0.5);
  long before = g_allocations.load();
  const Ur5IkResult a = SolveUr5Ik(pose);
  EXPECT_EQ(g_allocations.load() - before, 1);
  before = g_allocations.load();
  const Ur5IkResult b = SolveUr5Ik(pose, with_copies);
  EXPECT_EQ(g_allocations.load() - before, 1);
  before = g_allocations.load();
  const Ur5IkResult c = SolveUr5Ik(far);
  EXPECT_EQ(g_allocations.load() - before, 0);
  before = g_allocations.load();
  const std::optional<Vector6d> n = NearestSolution(a, Vector6d::Zero());
  EXPECT_EQ(g_allocations.load() - before, 0);
  EXPECT_EQ(a.solutions.size(), 8u);
  EXPECT_EQ(b.solutions.size(), 512u);
  EXPECT_TRUE(c.solutions.empty());
  EXPECT_TRUE(n.has_value());
}

}  // namespace
}  // namespace synergos::ik
