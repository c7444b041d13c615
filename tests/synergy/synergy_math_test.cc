// Synergy maths against closed forms and properties (thesis Sections 3.1, 3.2, 4.2.3, 4.4.2).

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/synergy/angle_adjust.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/embedding.h"
#include "core/synergy/finite_difference.h"
#include "core/synergy/human_likeness.h"
#include "core/synergy/likeness.h"
#include "core/synergy/vector_field.h"

namespace synergos::synergy {
namespace {

using ::testing::HasSubstr;

std::vector<CoordinateKind> Linear(int n) {
  return std::vector<CoordinateKind>(n, CoordinateKind::kLinear);
}

Eigen::MatrixXd Gaussian(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

Eigen::MatrixXd RandomRotation(int n, std::mt19937_64& rng) {
  Eigen::HouseholderQR<Eigen::MatrixXd> qr(Gaussian(n, n, rng));
  return qr.householderQ();
}

// Samples of N(mu, U diag(sigma²) Uᵀ) with random U.
Eigen::MatrixXd CorrelatedSamples(int count, const Eigen::VectorXd& mean, const Eigen::VectorXd& sigma,
                                  std::mt19937_64& rng) {
  const int n = static_cast<int>(mean.size());
  const Eigen::MatrixXd u = RandomRotation(n, rng);
  Eigen::MatrixXd z = Gaussian(count, n, rng) * sigma.asDiagonal() * u.transpose();
  return z.rowwise() + mean.transpose();
}

SynergyBasis RandomBasis(int n, int count, std::mt19937_64& rng) {
  Eigen::VectorXd sigma(n);
  for (int j = 0; j < n; ++j) sigma(j) = 0.1 + 1.0 / (1.0 + j);
  return ComputeBasis(CorrelatedSamples(count, Gaussian(n, 1, rng).col(0), sigma, rng), Linear(n));
}

// A basis built exactly from μ, U and σ (no sampling error).
SynergyBasis ExactBasis(const Eigen::VectorXd& mean, const Eigen::MatrixXd& axes,
                        const Eigen::VectorXd& sigma) {
  SynergyBasis b;
  b.mean = mean;
  b.axes = axes;
  b.sigma = sigma;
  b.covariance = axes * sigma.array().square().matrix().asDiagonal() * axes.transpose();
  b.num_samples = 1000;
  b.kinds = Linear(static_cast<int>(mean.size()));
  return b;
}

template <typename Fn>
void ExpectInvalid(Fn fn, const std::string& field, const std::string& text = "") {
  try {
    fn();
    ADD_FAILURE() << "expected InvalidArgument naming " << field;
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), field) << e.what();
    EXPECT_THAT(e.what(), HasSubstr(field));
    if (!text.empty()) {
      EXPECT_THAT(e.what(), HasSubstr(text));
    }
  }
}

// ---- bases -----------------------------------------------------------------------------------

TEST(SynergyBasisTest, SortedAxesWithSignRuleReconstructCovariance) {
  std::mt19937_64 rng(1);
  const SynergyBasis b = RandomBasis(6, 500, rng);
  ASSERT_EQ(b.dimension(), 6);
  EXPECT_EQ(b.num_samples, 500);
  for (int j = 0; j + 1 < 6; ++j) EXPECT_GE(b.sigma(j), b.sigma(j + 1));
  EXPECT_TRUE((b.axes.transpose() * b.axes).isIdentity(1e-12));
  const Eigen::MatrixXd rebuilt =
      b.axes * b.sigma.array().square().matrix().asDiagonal() * b.axes.transpose();
  EXPECT_TRUE(rebuilt.isApprox(b.covariance, 1e-10));
  for (int j = 0; j < 6; ++j) {
    Eigen::Index largest;
    b.axes.col(j).cwiseAbs().maxCoeff(&largest);
    EXPECT_GT(b.axes(largest, j), 0.0) << "column " << j;
  }
}

TEST(SynergyBasisTest, KnownTwoDimensionalCase) {
  // Samples on the line x2 = -x1: one synergy along (1, -1)/√2, sign rule picks (+, -) (tie -> index 0).
  Eigen::MatrixXd s(4, 2);
  s << -3, 3, -1, 1, 1, -1, 3, -3;
  const SynergyBasis b = ComputeBasis(s, Linear(2));
  EXPECT_NEAR(b.sigma(0), std::sqrt(40.0 / 3.0), 1e-12);
  EXPECT_NEAR(b.sigma(1), 0.0, 1e-7);
  EXPECT_NEAR(b.axes(0, 0), 1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_NEAR(b.axes(1, 0), -1.0 / std::sqrt(2.0), 1e-12);
  EXPECT_TRUE(b.mean.isZero(1e-15));
}

TEST(SynergyBasisTest, BadInputNamesTheField) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Random(5, 3);
  s(2, 1) = std::nan("");
  ExpectInvalid([&] { ComputeBasis(s, Linear(3)); }, "samples", "finite");
  ExpectInvalid([&] { ComputeBasis(Eigen::MatrixXd::Random(1, 3), Linear(3)); }, "samples", "got 1");
  ExpectInvalid([&] { ComputeBasis(Eigen::MatrixXd::Random(5, 3), Linear(2)); }, "kinds",
                "expected one kind per coordinate (3), got 2");
  ExpectInvalid([&] { ComputeFirstOrderBasis(Eigen::MatrixXd::Random(1, 3)); }, "velocities");
}

// ---- task likeness ---------------------------------------------------------------------------

TEST(TaskLikenessTest, LikenessWithItselfIsOne) {
  std::mt19937_64 rng(2);
  for (int n : {2, 12, 47}) {
    const SynergyBasis a = RandomBasis(n, 400, rng);
    EXPECT_NEAR(TaskLikeness(a, a), 1.0, 1e-12) << "n = " << n;
    // Fewer samples than coordinates: singular covariance, regularised.
    const SynergyBasis s = RandomBasis(n, n / 2 + 2, rng);
    EXPECT_NEAR(TaskLikeness(s, s), 1.0, 1e-9) << "singular, n = " << n;
  }
}

TEST(TaskLikenessTest, SymmetricAndInUnitInterval) {
  std::mt19937_64 rng(3);
  for (int n : {2, 12, 47}) {
    for (int trial = 0; trial < 5; ++trial) {
      SynergyBasis a = RandomBasis(n, 300, rng);
      SynergyBasis b = RandomBasis(n, 300, rng);
      b.mean = a.mean + 0.05 * (b.mean - a.mean);  // keep L well above underflow
      const double ab = TaskLikeness(a, b);
      EXPECT_NEAR(ab, TaskLikeness(b, a), 1e-12 * std::max(1.0, ab));
      EXPECT_GT(ab, 0.0);
      EXPECT_LE(ab, 1.0);
      EXPECT_LT(ab, 1.0);
      EXPECT_NEAR(Proximity(a, b), 1.0 - ab, 1e-15);
    }
  }
}

TEST(TaskLikenessTest, FallsAsMeansSeparate) {
  std::mt19937_64 rng(4);
  for (int n : {2, 12, 47}) {
    const SynergyBasis a = RandomBasis(n, 300, rng);
    const Eigen::VectorXd dir = Gaussian(n, 1, rng).col(0).normalized();
    double previous = 1.0 + 1e-12;
    for (double t : {0.0, 0.05, 0.1, 0.2, 0.4, 0.8, 1.6}) {
      SynergyBasis b = a;
      b.mean = a.mean + t * dir;
      const double l = TaskLikeness(a, b);
      EXPECT_LT(l, previous) << "n = " << n << " t = " << t;
      previous = l;
    }
    // Far apart: L underflows gracefully, log L stays finite.
    SynergyBasis far = a;
    far.mean = a.mean + 100.0 * dir;
    EXPECT_TRUE(std::isfinite(LogTaskLikeness(a, far)));
    EXPECT_LT(LogTaskLikeness(a, far), -100.0);
  }
}

TEST(TaskLikenessTest, FallsAsCovariancesRotateApart) {
  std::mt19937_64 rng(5);
  for (int n : {2, 12, 47}) {
    const Eigen::MatrixXd frame = RandomRotation(n, rng);
    Eigen::VectorXd sigma(n);
    for (int j = 0; j < n; ++j) sigma(j) = 2.0 / (1.0 + j);
    const Eigen::VectorXd mean = Eigen::VectorXd::Zero(n);
    const SynergyBasis a = ExactBasis(mean, frame, sigma);
    double previous = 1.0 + 1e-12;
    for (double angle : {0.0, 0.1, 0.3, 0.6, 1.0, 1.3, kPi / 2}) {
      // Rotate the plane of the two leading synergies by `angle`.
      Eigen::MatrixXd g = Eigen::MatrixXd::Identity(n, n);
      g(0, 0) = std::cos(angle);
      g(0, 1) = -std::sin(angle);
      g(1, 0) = std::sin(angle);
      g(1, 1) = std::cos(angle);
      const SynergyBasis b = ExactBasis(mean, frame * g, sigma);
      const double l = TaskLikeness(a, b);
      EXPECT_LT(l, previous) << "n = " << n << " angle = " << angle;
      EXPECT_GT(l, 0.0);
      previous = l;
    }
  }
}

TEST(TaskLikenessTest, AngularMeanDifferencesAreWrapped) {
  const Eigen::MatrixXd axes = Eigen::MatrixXd::Identity(2, 2);
  const Eigen::VectorXd sigma = Eigen::Vector2d(0.3, 0.1);
  SynergyBasis a = ExactBasis(Eigen::Vector2d(3.1, 0.0), axes, sigma);
  SynergyBasis b = ExactBasis(Eigen::Vector2d(-3.1, 0.0), axes, sigma);
  SynergyBasis near = ExactBasis(Eigen::Vector2d(3.1 + (kTwoPi - 6.2), 0.0), axes, sigma);
  a.kinds = b.kinds = near.kinds = {CoordinateKind::kAngular, CoordinateKind::kLinear};
  EXPECT_NEAR(TaskLikeness(a, b), TaskLikeness(a, near), 1e-12);
  EXPECT_GT(TaskLikeness(a, b), 0.9);
}

TEST(TaskLikenessTest, BadInputNamesTheField) {
  std::mt19937_64 rng(6);
  const SynergyBasis a = RandomBasis(3, 50, rng);
  const SynergyBasis b = RandomBasis(4, 50, rng);
  ExpectInvalid([&] { TaskLikeness(a, b); }, "b", "same dimension as a (3), got 4");
  SynergyBasis c = a;
  c.kinds[1] = CoordinateKind::kAngular;
  ExpectInvalid([&] { TaskLikeness(a, c); }, "b.kinds");
  SynergyBasis d = a;
  d.covariance(0, 0) = std::nan("");
  ExpectInvalid([&] { TaskLikeness(a, d); }, "b.covariance", "finite");
  SynergyBasis e = a;
  e.sigma *= 10.0;
  ExpectInvalid([&] { TaskLikeness(a, e); }, "sigma");
}

// ---- synergy box -----------------------------------------------------------------------------

TEST(SynergyBoxTest, InverseErfMatchesErf) {
  EXPECT_NEAR(InverseErf(0.5), 0.47693627620446987338, 1e-15);
  EXPECT_EQ(InverseErf(0.0), 0.0);
  EXPECT_TRUE(std::isinf(InverseErf(1.0)));
  for (double y = -0.999; y < 1.0; y += 0.0137) {
    EXPECT_NEAR(std::erf(InverseErf(y)), y, 4e-16) << y;
  }
  for (double c : {1e-3, 1e-6, 1e-9, 1e-12, 1e-15}) {
    const double x = InverseErf(1.0 - c);
    EXPECT_NEAR(std::erfc(x) / c, 1.0, 1e-3) << c;  // limited by the representation of 1 - c
  }
  ExpectInvalid([] { InverseErf(1.5); }, "y");
  ExpectInvalid([] { InverseErf(std::nan("")); }, "y");
}

TEST(SynergyBoxTest, LambdaOfKnownProbabilities) {
  EXPECT_NEAR(BoxLambda(0.05, 1), 1.959963984540054, 1e-12);
  EXPECT_NEAR(BoxLambda(1.0 - std::erf(1.0 / std::sqrt(2.0)), 1), 1.0, 1e-12);
  // Eq 3.2: per-axis probability (1 - α)^(1/n), so λ grows with n.
  EXPECT_NEAR(std::pow(std::erf(BoxLambda(0.05, 47) / std::sqrt(2.0)), 47), 0.95, 1e-12);
  EXPECT_GT(BoxLambda(0.05, 47), BoxLambda(0.05, 12));
  ExpectInvalid([] { BoxLambda(0.0, 3); }, "alpha");
  ExpectInvalid([] { BoxLambda(0.05, 0); }, "n");
}

// The whole box B (β = 0, k = n) holds 1 - α of Gaussian samples (Eq 3.8).
TEST(SynergyBoxTest, BoxHoldsOneMinusAlphaOfGaussianSamples) {
  std::mt19937_64 rng(7);
  constexpr int kSamples = 40000;  // std of the fraction ~0.0011 at 0.95: ±1 % is ~9 standard deviations
  for (int n : {2, 12, 47}) {
    for (double alpha : {0.05, 0.3}) {
      Eigen::VectorXd sigma(n);
      for (int j = 0; j < n; ++j) sigma(j) = 3.0 / (1.0 + j);
      const Eigen::MatrixXd axes = RandomRotation(n, rng);
      const Eigen::VectorXd mean = Gaussian(n, 1, rng).col(0);
      const SynergyBox box(ExactBasis(mean, axes, sigma), SynergyBoxParams{alpha, 0.0});
      ASSERT_EQ(box.dimension(), n);
      const Eigen::MatrixXd z = Gaussian(kSamples, n, rng);
      int inside = 0;
      for (int s = 0; s < kSamples; ++s) {
        const Eigen::VectorXd q = mean + axes * sigma.cwiseProduct(z.row(s).transpose());
        inside += box.Contains(q, 1e-9) ? 1 : 0;
      }
      EXPECT_NEAR(static_cast<double>(inside) / kSamples, 1.0 - alpha, 0.01)
          << "n = " << n << " alpha = " << alpha;
    }
  }
}

TEST(SynergyBoxTest, EstimatedBasisBoxHoldsOneMinusAlphaOfFreshSamples) {
  std::mt19937_64 rng(8);
  const int n = 12;
  Eigen::VectorXd sigma(n);
  for (int j = 0; j < n; ++j) sigma(j) = 1.0 + j;
  const Eigen::VectorXd mean = Eigen::VectorXd::LinSpaced(n, -1.0, 1.0);
  const Eigen::MatrixXd all = CorrelatedSamples(80000, mean, sigma, rng);
  const SynergyBox box(ComputeBasis(all.topRows(40000), Linear(n)), SynergyBoxParams{0.05, 0.0});
  int inside = 0;
  for (int s = 40000; s < 80000; ++s) inside += box.ContainsProjection(all.row(s).transpose()) ? 1 : 0;
  EXPECT_NEAR(inside / 40000.0, 0.95, 0.01);
}

TEST(SynergyBoxTest, ReducedDimensionUsesVariancesNotDeviations) {
  // Variances 9, 4, 1, 0.25 (total 14.25): 95 % = 13.54 needs 3 synergies; with σ instead of σ²
  // (3, 2, 1, 0.5 of 6.5, 95 % = 6.175) it would also be 3, so use β = 0.1: σ² needs 2 (13 >= 12.8),
  // σ would need 3 (5 < 5.85).
  const Eigen::Vector4d sigma(3, 2, 1, 0.5);
  EXPECT_EQ(ReducedDimension(sigma, 0.05), 3);
  EXPECT_EQ(ReducedDimension(sigma, 0.10), 2);
  EXPECT_EQ(ReducedDimension(sigma, 0.0), 4);
  EXPECT_EQ(ReducedDimension(Eigen::Vector4d::Zero(), 0.05), 0);
  ExpectInvalid([&] { ReducedDimension(sigma, 1.0); }, "beta");
}

TEST(SynergyBoxTest, MappingProjectionSamplingAndContainment) {
  std::mt19937_64 rng(9);
  const int n = 6;
  const Eigen::MatrixXd axes = RandomRotation(n, rng);
  Eigen::VectorXd sigma(n);
  sigma << 3, 2, 1, 0.1, 0.05, 0.01;
  const Eigen::VectorXd mean = Gaussian(n, 1, rng).col(0);
  const SynergyBox box(ExactBasis(mean, axes, sigma), SynergyBoxParams{0.05, 0.05});
  ASSERT_EQ(box.dimension(), 3);
  ASSERT_EQ(box.ambient_dimension(), n);
  EXPECT_TRUE(box.half_widths().isApprox(box.lambda() * sigma.head(3)));

  std::mt19937_64 a(42), b(42);
  for (int s = 0; s < 200; ++s) {
    const Eigen::VectorXd z = box.SampleCoordinates(a);
    EXPECT_TRUE((z.array().abs() <= box.half_widths().array()).all());
    const Eigen::VectorXd q = box.ToConfiguration(z);
    EXPECT_TRUE(box.ToBoxCoordinates(q).isApprox(z, 1e-12));
    EXPECT_TRUE(box.Contains(q));
    EXPECT_TRUE(box.Sample(b).isApprox(q, 0.0));  // same seed, same draws
  }

  // Project: the clamped projection is the closest point of B_k (checked against many box points).
  std::mt19937_64 probe(10);
  for (int trial = 0; trial < 20; ++trial) {
    const Eigen::VectorXd q = mean + 6.0 * Gaussian(n, 1, rng).col(0);
    const Eigen::VectorXd p = box.Project(q);
    EXPECT_TRUE(box.Contains(p, 1e-9));
    const double best = (p - q).norm();
    for (int s = 0; s < 2000; ++s) EXPECT_GE((box.Sample(probe) - q).norm(), best - 1e-12);
    // Corners and face points too (uniform samples rarely reach them).
    Eigen::VectorXd corner = box.ToBoxCoordinates(q).cwiseSign().cwiseProduct(box.half_widths());
    EXPECT_GE((box.ToConfiguration(corner) - q).norm(), best - 1e-12);
    EXPECT_TRUE(box.Project(p).isApprox(p, 1e-12));
  }
  // A point off the flat is not contained, though its projection is.
  const Eigen::VectorXd off = mean + 0.5 * axes.col(5);
  EXPECT_FALSE(box.Contains(off));
  EXPECT_TRUE(box.ContainsProjection(off));

  ExpectInvalid([&] { box.ToConfiguration(Eigen::VectorXd::Zero(2)); }, "z", "expected 3 values, got 2");
  ExpectInvalid([&] { box.Project(Eigen::VectorXd::Zero(5)); }, "q", "expected 6 values, got 5");
  Eigen::VectorXd nan_q = mean;
  nan_q(0) = std::nan("");
  ExpectInvalid([&] { box.ContainsProjection(nan_q); }, "q", "finite");
  ExpectInvalid([&] { SynergyBox(ExactBasis(mean, axes, sigma), SynergyBoxParams{1.0, 0.05}); }, "alpha");
}

// ---- finite differences ----------------------------------------------------------------------

TEST(FiniteDifferenceTest, FornbergKnownWeights) {
  auto expect = [](const std::vector<double>& got, const std::vector<double>& want) {
    ASSERT_EQ(got.size(), want.size());
    for (size_t i = 0; i < got.size(); ++i) EXPECT_NEAR(got[i], want[i], 1e-14) << i;
  };
  expect(FornbergWeights(1, 0.0, {-1, 0, 1}), {-0.5, 0.0, 0.5});
  expect(FornbergWeights(1, 0.0, {0, 1, 2}), {-1.5, 2.0, -0.5});
  expect(FornbergWeights(1, 2.0, {0, 1, 2}), {0.5, -2.0, 1.5});
  expect(FornbergWeights(1, 0.0, {-2, -1, 0, 1, 2}), {1.0 / 12, -2.0 / 3, 0.0, 2.0 / 3, -1.0 / 12});
  expect(FornbergWeights(2, 0.0, {-1, 0, 1}), {1.0, -2.0, 1.0});
  ExpectInvalid([] { FornbergWeights(1, 0.0, {0, 1, 1}); }, "nodes", "distinct");
  ExpectInvalid([] { FornbergWeights(2, 0.0, {0, 1}); }, "nodes");
}

// Eq 3.1 with m + 1-point stencils is exact on polynomials of degree <= m, at the ends too.
TEST(FiniteDifferenceTest, ExactOnPolynomialsUpToOrder) {
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coef(-1.0, 1.0);
  for (int m : {2, 4, 6, 8}) {
    for (int count : {m + 1, m + 2, 3 * m / 2, 40}) {
      if (count <= m) continue;
      const double t0 = 0.3;
      const double h = 0.05;
      const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(count, t0, t0 + h * (count - 1));
      // Column d is a random polynomial of degree d, for d = 0..m.
      Eigen::MatrixXd q(count, m + 1);
      Eigen::MatrixXd dq(count, m + 1);
      for (int d = 0; d <= m; ++d) {
        std::vector<double> c(d + 1);
        for (double& x : c) x = coef(rng);
        for (int k = 0; k < count; ++k) {
          double value = 0.0, slope = 0.0;
          for (int p = d; p >= 0; --p) {
            value = value * t(k) + c[p];
            if (p > 0) slope = slope * t(k) + p * c[p];
          }
          q(k, d) = value;
          dq(k, d) = slope;
        }
      }
      FiniteDifferenceParams params;
      params.order = m;
      const VelocityEstimate v = EstimateVelocities(t, q, params);
      EXPECT_FALSE(v.resampled);
      EXPECT_NEAR(v.rate, 1.0 / h, 1e-9);
      const double scale = std::max(1.0, dq.cwiseAbs().maxCoeff());
      for (int k = 0; k < count; ++k) {
        for (int d = 0; d <= m; ++d) {
          EXPECT_NEAR(v.velocities(k, d), dq(k, d), 1e-9 * scale)
              << "m=" << m << " M=" << count << " k=" << k << " degree=" << d;
        }
      }
    }
  }
}

TEST(FiniteDifferenceTest, NonUniformTimeStampsAreResampledAndFlagged) {
  const int count = 50;
  Eigen::VectorXd t(count);
  for (int k = 0; k < count; ++k) t(k) = 0.01 * k + (k % 3 == 1 ? 0.003 : 0.0);
  t(count - 1) = 0.01 * (count - 1);
  Eigen::MatrixXd q(count, 2);
  q.col(0) = 2.0 * t.array() + 1.0;
  q.col(1) = -0.5 * t.array();
  const VelocityEstimate v = EstimateVelocities(t, q);
  EXPECT_TRUE(v.resampled);
  EXPECT_NEAR(v.rate, 100.0, 1e-9);
  ASSERT_EQ(v.times.size(), count);
  EXPECT_NEAR(v.times(1) - v.times(0), 0.01, 1e-12);
  for (int k = 0; k < count; ++k) {
    EXPECT_NEAR(v.velocities(k, 0), 2.0, 1e-9);
    EXPECT_NEAR(v.velocities(k, 1), -0.5, 1e-9);
    EXPECT_NEAR(v.configurations(k, 0), 2.0 * v.times(k) + 1.0, 1e-12);
  }
  // Jitter within the tolerance keeps the recording as it is.
  Eigen::VectorXd small = Eigen::VectorXd::LinSpaced(count, 0.0, 0.49);
  small(7) += 1e-7;
  EXPECT_FALSE(EstimateVelocities(small, q).resampled);
}

TEST(FiniteDifferenceTest, ContinuousJointDifferencesAreWrapped) {
  const int count = 60;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(count, 0.0, 5.9);
  Eigen::MatrixXd q(count, 1);
  for (int k = 0; k < count; ++k) q(k, 0) = WrapToPi(2.5 + 1.5 * t(k));  // crosses ±π several times
  FiniteDifferenceParams params;
  params.continuous = {true};
  const VelocityEstimate v = EstimateVelocities(t, q, params);
  for (int k = 0; k < count; ++k) EXPECT_NEAR(v.velocities(k, 0), 1.5, 1e-9) << k;
  params.continuous.clear();
  EXPECT_GT(EstimateVelocities(t, q, params).velocities.cwiseAbs().maxCoeff(), 10.0);
}

TEST(FiniteDifferenceTest, BadInputNamesTheField) {
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(10, 0.0, 0.9);
  const Eigen::MatrixXd q = Eigen::MatrixXd::Random(10, 3);
  FiniteDifferenceParams odd;
  odd.order = 3;
  ExpectInvalid([&] { EstimateVelocities(t, q, odd); }, "order", "got 3");
  FiniteDifferenceParams big;
  big.order = 10;
  ExpectInvalid([&] { EstimateVelocities(t, q, big); }, "configurations", "got 10");
  ExpectInvalid([&] { EstimateVelocities(t.head(9), q); }, "times", "expected 10 values, got 9");
  Eigen::VectorXd back = t;
  back(4) = back(3);
  ExpectInvalid([&] { EstimateVelocities(back, q); }, "times", "strictly increasing");
  Eigen::MatrixXd nan_q = q;
  nan_q(5, 2) = std::nan("");
  ExpectInvalid([&] { EstimateVelocities(t, nan_q); }, "configurations", "finite");
  FiniteDifferenceParams flags;
  flags.continuous = {true, false};
  ExpectInvalid([&] { EstimateVelocities(t, q, flags); }, "continuous", "expected 0 or 3 flags, got 2");
  ExpectInvalid([&] { EstimateVelocities(t.head(1), q.topRows(1)); }, "configurations");
}

// ---- angle adjustment ------------------------------------------------------------------------

double Variance(const Eigen::VectorXd& x) {
  return (x.array() - x.mean()).square().sum() / (x.size() - 1);
}

TEST(AngleAdjustTest, SamplesAroundPiAreGrouped) {
  Eigen::MatrixXd s(6, 2);
  s.col(0) << 3.0, -3.1, 3.1, 3.05, 2.9, 2.95 - kTwoPi;  // a UR5-like joint in [-2π, 2π]
  s.col(1) << 0.1, 0.2, 0.3, 0.4, 0.5, 0.6;              // a joint with range [-π, π]: untouched
  const Eigen::MatrixXd before = s;
  const AngleAdjustment adj =
      AdjustWideRangeAngles(s, Eigen::Vector2d(-kTwoPi, -kPi), Eigen::Vector2d(kTwoPi, kPi));
  EXPECT_TRUE(adj.processed(0));
  EXPECT_FALSE(adj.processed(1));
  EXPECT_EQ(s.col(1), before.col(1));
  EXPECT_GT(adj.mean_angle(0), 2.9);  // Eq 3.12: circular mean, positive side of π here
  EXPECT_LT(adj.mean_angle(0), kPi);
  EXPECT_GT(adj.resultant_length(0), 0.95);
  EXPECT_NEAR(s(1, 0), -3.1 + kTwoPi, 1e-15);  // Eq 3.13: θ - sign(θ) 2π
  EXPECT_NEAR(s(5, 0), 2.95, 1e-14);
  EXPECT_EQ(s(0, 0), 3.0);  // |θ - θ̄| <= π: kept
  EXPECT_EQ(adj.num_shifted, 2);
  for (int k = 0; k < 6; ++k) EXPECT_LE(std::abs(s(k, 0) - adj.mean_angle(0)), kPi);
  EXPECT_LT(Variance(s.col(0)), 0.02);
  EXPECT_GT(Variance(before.col(0)), 5.0);
}

TEST(AngleAdjustTest, GroupsOnTheSideOfTheCircularMean) {
  // Mean just below -π side: values near +π are moved down by 2π, not the others up.
  Eigen::MatrixXd s(4, 1);
  s.col(0) << -3.0, -3.1, -3.05, 3.1;
  const AngleAdjustment adj =
      AdjustWideRangeAngles(s, Eigen::VectorXd::Constant(1, -kTwoPi), Eigen::VectorXd::Constant(1, kTwoPi));
  EXPECT_LT(adj.mean_angle(0), -2.9);
  EXPECT_NEAR(s(3, 0), 3.1 - kTwoPi, 1e-15);
  EXPECT_EQ(s(0, 0), -3.0);
}

TEST(AngleAdjustTest, ValuesNearZeroGivenAsTwoPiAreShifted) {
  Eigen::MatrixXd s(4, 1);
  s.col(0) << 0.1, -0.2, kTwoPi - 0.05, 0.0;
  AdjustWideRangeAngles(s, Eigen::VectorXd::Constant(1, -kTwoPi), Eigen::VectorXd::Constant(1, kTwoPi));
  EXPECT_NEAR(s(2, 0), -0.05, 1e-15);
}

TEST(AngleAdjustTest, UniformlySpreadAnglesUseZeroMean) {
  Eigen::MatrixXd s(4, 1);
  s.col(0) << 0.0, kPi / 2, kPi, -kPi / 2;
  const AngleAdjustment adj =
      AdjustWideRangeAngles(s, Eigen::VectorXd::Constant(1, -kTwoPi), Eigen::VectorXd::Constant(1, kTwoPi));
  EXPECT_EQ(adj.mean_angle(0), 0.0);
  EXPECT_LT(adj.resultant_length(0), 1e-12);
  EXPECT_EQ(adj.num_shifted, 0);  // |θ - 0| <= π for all
}

TEST(AngleAdjustTest, OffCentreRangeAndLimits) {
  // Range [0, 3π] (centre 1.5π, wider than 2π): values near 0 and near 2π are the same angle.
  // Eq 3.12-3.13 work on θ - 1.5π, so the group is placed within π of the range centre: the
  // values near 0 move up to near 2π.
  Eigen::MatrixXd s(4, 1);
  s.col(0) << 0.1, 0.2, kTwoPi + 0.15, 0.05;
  AdjustWideRangeAngles(s, Eigen::VectorXd::Constant(1, 0.0), Eigen::VectorXd::Constant(1, 3 * kPi));
  EXPECT_NEAR(s(0, 0), kTwoPi + 0.1, 1e-14);
  EXPECT_NEAR(s(1, 0), kTwoPi + 0.2, 1e-14);
  EXPECT_EQ(s(2, 0), kTwoPi + 0.15);
  EXPECT_NEAR(s(3, 0), kTwoPi + 0.05, 1e-14);
  // Range [-1.2π, 1.2π]: the shift of -0.1 (mean near π) would land at 2π - 0.1 > 1.2π: kept.
  Eigen::MatrixXd t(5, 1);
  t.col(0) << 3.0, 3.1, -3.1, 3.05, -0.1;
  const AngleAdjustment adj = AdjustWideRangeAngles(t, Eigen::VectorXd::Constant(1, -1.2 * kPi),
                                                    Eigen::VectorXd::Constant(1, 1.2 * kPi));
  EXPECT_EQ(adj.num_kept_out_of_limits, 1);
  EXPECT_EQ(t(4, 0), -0.1);
  EXPECT_NEAR(t(2, 0), -3.1 + kTwoPi, 1e-15);
}

TEST(AngleAdjustTest, UnlimitedJointUsesNearestRepresentative) {
  Eigen::MatrixXd s(3, 1);
  s.col(0) << 0.1, 0.2, 0.15 + 3 * kTwoPi;
  const double inf = std::numeric_limits<double>::infinity();
  AdjustWideRangeAngles(s, Eigen::VectorXd::Constant(1, -inf), Eigen::VectorXd::Constant(1, inf));
  EXPECT_NEAR(s(2, 0), 0.15, 1e-12);
}

TEST(AngleAdjustTest, BadInputNamesTheField) {
  Eigen::MatrixXd s = Eigen::MatrixXd::Zero(3, 2);
  ExpectInvalid([&] { AdjustWideRangeAngles(s, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Ones(2)); },
                "lower", "expected 2 values, got 3");
  ExpectInvalid([&] { AdjustWideRangeAngles(s, Eigen::VectorXd::Ones(2), Eigen::VectorXd::Zero(2)); },
                "upper");
  s(0, 0) = std::nan("");
  ExpectInvalid([&] { AdjustWideRangeAngles(s, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Ones(2)); },
                "samples");
}

// ---- embedding -------------------------------------------------------------------------------

Eigen::MatrixXd PairwiseDistances(const Eigen::MatrixXd& x) {
  Eigen::MatrixXd d(x.rows(), x.rows());
  for (Eigen::Index i = 0; i < x.rows(); ++i) {
    for (Eigen::Index j = 0; j < x.rows(); ++j) d(i, j) = (x.row(i) - x.row(j)).norm();
  }
  return d;
}

TEST(EmbeddingTest, RecoversPlanarDistancesExactly) {
  std::mt19937_64 rng(12);
  const Eigen::MatrixXd planar = 0.3 * Gaussian(7, 2, rng);
  const Eigen::MatrixXd d = PairwiseDistances(planar);
  for (int dim : {2, 3}) {
    EmbeddingParams params;
    params.dimension = dim;
    const Embedding e = EmbedProximities(d, params);
    ASSERT_EQ(e.points.rows(), 7);
    ASSERT_EQ(e.points.cols(), dim);
    EXPECT_LT(e.residual, 1e-9) << "dimension " << dim;
    EXPECT_TRUE(PairwiseDistances(e.points).isApprox(d, 1e-8));
  }
}

TEST(EmbeddingTest, RefinementReducesTheMaximumRelativeError) {
  std::mt19937_64 rng(13);
  Eigen::MatrixXd d = PairwiseDistances(Gaussian(8, 4, rng));  // truly 4-D, embedded in 2-D
  const Embedding e = EmbedProximities(d);
  EXPECT_GT(e.residual, 0.0);
  EXPECT_LT(e.residual, e.initial_residual);
  const Eigen::MatrixXd got = PairwiseDistances(e.points);
  double worst = 0.0;
  for (int i = 0; i < 8; ++i)
    for (int j = i + 1; j < 8; ++j) worst = std::max(worst, std::abs(got(i, j) - d(i, j)) / d(i, j));
  EXPECT_NEAR(worst, e.residual, 1e-12);
  // Deterministic.
  EXPECT_EQ(EmbedProximities(d).points, e.points);
}

TEST(EmbeddingTest, ThesisTable43IsNearlyPlanar) {
  // Table 4.3 likeness values (Assembly, Pouring, Box, Free-movement) turned into D = 1 - L.
  Eigen::Matrix4d l;
  l << 1, 0.1081, 0.0114, 0.6104, 0.1081, 1, 0.0035, 0.5699, 0.0114, 0.0035, 1, 0.6829, 0.6104, 0.5699,
      0.6829, 1;
  const Eigen::MatrixXd d = Eigen::Matrix4d::Ones() - l;
  EmbeddingParams three;
  three.dimension = 3;
  const Embedding e3 = EmbedProximities(d, three);
  const Embedding e2 = EmbedProximities(d);
  EXPECT_LE(e3.residual, e3.initial_residual);
  EXPECT_LE(e2.residual, e2.initial_residual);
  // D violates the triangle inequality: D(Ass,Box) = 0.9886 > D(Ass,Free) + D(Free,Box) = 0.7067,
  // so any embedding has a relative error >= (0.9886 - 0.7067) / (0.9886 + 0.7067) = 0.1663.
  // Other triangles make it worse: a seeded random-restart search (300 starts) finds 0.196466 in
  // both 2-D and 3-D, i.e. the four tasks are coplanar at the optimum, as Section 4.2.3 reports.
  EXPECT_GE(e3.residual, 0.1662);
  EXPECT_NEAR(e3.residual, 0.196466, 1e-4);
  EXPECT_NEAR(e2.residual, 0.196466, 1e-4);
  std::printf("table 4.3 embedding residual: 3-D %.4f (MDS %.4f), 2-D %.4f (MDS %.4f)\n", e3.residual,
              e3.initial_residual, e2.residual, e2.initial_residual);
}

TEST(EmbeddingTest, BadInputNamesTheField) {
  Eigen::Matrix3d d;
  d << 0, 1, 2, 1, 0, 1, 2, 1.5, 0;
  ExpectInvalid([&] { EmbedProximities(d); }, "proximities", "symmetric");
  d << 0, 1, 0, 1, 0, 1, 0, 1, 0;
  ExpectInvalid([&] { EmbedProximities(d); }, "proximities", "> 0");
  ExpectInvalid([&] { EmbedProximities(Eigen::MatrixXd::Zero(2, 3)); }, "proximities", "square");
  ExpectInvalid([&] { EmbedProximities(Eigen::MatrixXd::Zero(1, 1)); }, "proximities", "at least 2");
  EmbeddingParams p;
  p.dimension = 4;
  ExpectInvalid(
      [&] { EmbedProximities(Eigen::Matrix2d(Eigen::Matrix2d::Ones() - Eigen::Matrix2d::Identity()), p); },
      "dimension");
}

// ---- human-likeness --------------------------------------------------------------------------

class ConstantField : public FirstOrderField {
 public:
  explicit ConstantField(SynergyBasis basis) : basis_(std::move(basis)) {}
  const SynergyBasis* BasisAt(const Eigen::VectorXd&) const override { return &basis_; }

 private:
  SynergyBasis basis_;
};

class EmptyField : public FirstOrderField {
 public:
  const SynergyBasis* BasisAt(const Eigen::VectorXd&) const override { return nullptr; }
};

// Basis only where q(0) < 0.
class HalfField : public FirstOrderField {
 public:
  explicit HalfField(SynergyBasis basis) : basis_(std::move(basis)) {}
  const SynergyBasis* BasisAt(const Eigen::VectorXd& q) const override {
    return q(0) < 0.0 ? &basis_ : nullptr;
  }

 private:
  SynergyBasis basis_;
};

std::vector<Eigen::VectorXd> Line(const Eigen::VectorXd& from, const Eigen::VectorXd& step, int segments) {
  std::vector<Eigen::VectorXd> path;
  for (int i = 0; i <= segments; ++i) path.push_back(from + i * step);
  return path;
}

TEST(HumanLikenessTest, AlongMainSynergyBeatsAcrossIt) {
  std::mt19937_64 rng(14);
  for (int n : {2, 12, 47}) {
    // Velocities centred at the origin, strongly along a random direction u.
    const Eigen::MatrixXd frame = RandomRotation(n, rng);
    Eigen::VectorXd sigma = Eigen::VectorXd::Constant(n, 0.05);
    sigma(0) = 1.0;
    const ConstantField field(ExactBasis(Eigen::VectorXd::Zero(n), frame, sigma));
    const Eigen::VectorXd u = frame.col(0);
    const Eigen::VectorXd across = frame.col(1);
    const Eigen::VectorXd start = Gaussian(n, 1, rng).col(0);
    const double along_h = HumanLikeness(field, Line(start, 0.01 * u, 20));
    const double across_h = HumanLikeness(field, Line(start, 0.01 * across, 20));
    EXPECT_GT(along_h, across_h) << "n = " << n;
    // μ = 0: ρ = 1, Φ_Σ = 1, η = 0 (acos near 1 turns rounding of 1e-16 into 1e-8).
    EXPECT_NEAR(along_h, 1.0, 1e-7);
    // Φ_Σ = 2·0.05² - 1, η = acos(Φ_Σ)/π = 0.968.
    EXPECT_NEAR(across_h, 1.0 - std::acos(2.0 * 0.0025 - 1.0) / kPi, 1e-9);
    EXPECT_NEAR(HumanLikeness(field, Line(start, -0.01 * u, 20)), 1.0, 1e-7);  // centred: sign-free
  }
}

TEST(HumanLikenessTest, FarFromOriginTheMeanDirectionDecides) {
  const int n = 3;
  Eigen::VectorXd mu(n);
  mu << 5.0, 0.0, 0.0;
  const ConstantField field(ExactBasis(mu, Eigen::MatrixXd::Identity(n, n), Eigen::Vector3d(0.3, 0.2, 0.1)));
  const Eigen::VectorXd start = Eigen::VectorXd::Zero(n);
  EXPECT_NEAR(Misalignment(field, start, Eigen::Vector3d(1, 0, 0)), 0.0, 1e-6);   // along μ: Φ_μ = 1
  EXPECT_NEAR(Misalignment(field, start, Eigen::Vector3d(-1, 0, 0)), 1.0, 1e-6);  // against μ
  EXPECT_NEAR(Misalignment(field, start, Eigen::Vector3d(0, 1, 0)), 0.5, 1e-6);   // orthogonal: Φ_μ = 0
  const double along = HumanLikeness(field, Line(start, Eigen::Vector3d(0.1, 0, 0), 10));
  const double slanted = HumanLikeness(field, Line(start, Eigen::Vector3d(0.1, 0.03, 0), 10));
  const double against = HumanLikeness(field, Line(start, Eigen::Vector3d(-0.1, 0, 0), 10));
  EXPECT_GT(along, slanted);
  EXPECT_GT(slanted, against);
}

TEST(HumanLikenessTest, NoBasisMeansMaximalMisalignment) {
  const EmptyField empty;
  const std::vector<Eigen::VectorXd> path = Line(Eigen::Vector2d(-1, 0), Eigen::Vector2d(0.1, 0.05), 20);
  EXPECT_EQ(Misalignment(empty, path[0], Eigen::Vector2d(1, 0)), 1.0);  // Algorithm 1, line 3
  EXPECT_EQ(HumanLikeness(empty, path), 0.0);
  // Half the path (by length) without a basis, half perfectly aligned: H = 1/2.
  const HalfField half(
      ExactBasis(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity(), Eigen::Vector2d(1.0, 1e-6)));
  const double h = HumanLikeness(half, Line(Eigen::Vector2d(-1, 0), Eigen::Vector2d(0.1, 0), 20));
  EXPECT_NEAR(h, 0.5, 1e-6);
}

TEST(HumanLikenessTest, EstimatedFirstOrderBasisFromARecording) {
  // A demonstration moving mostly along (1, 2) with a small wobble: first-order basis from Eq 3.1.
  const int count = 400;
  const Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(count, 0.0, 3.99);
  Eigen::MatrixXd q(count, 2);
  for (int k = 0; k < count; ++k) {
    const double s = std::sin(2.0 * t(k));
    q(k, 0) = 1.0 * s + 0.02 * std::sin(17.0 * t(k));
    q(k, 1) = 2.0 * s - 0.02 * std::cos(13.0 * t(k));
  }
  const SynergyBasis basis = ComputeFirstOrderBasis(EstimateVelocities(t, q).velocities);
  const ConstantField field(basis);
  const Eigen::Vector2d along = Eigen::Vector2d(1, 2).normalized() * 0.01;
  const Eigen::Vector2d across = Eigen::Vector2d(-2, 1).normalized() * 0.01;
  EXPECT_GT(HumanLikeness(field, Line(Eigen::Vector2d::Zero(), along, 30)),
            HumanLikeness(field, Line(Eigen::Vector2d::Zero(), across, 30)) + 0.5);
}

TEST(HumanLikenessTest, BadInputNamesTheField) {
  const ConstantField field(
      ExactBasis(Eigen::Vector2d::Zero(), Eigen::Matrix2d::Identity(), Eigen::Vector2d(1, 0.5)));
  ExpectInvalid([&] { HumanLikeness(field, {Eigen::Vector2d::Zero()}); }, "path", "at least 2");
  ExpectInvalid(
      [&] {
        HumanLikeness(field, {Eigen::Vector2d::Zero(), Eigen::Vector3d::Ones()});
      },
      "path[1]", "expected 2 values, got 3");
  ExpectInvalid(
      [&] {
        HumanLikeness(field, {Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()});
      },
      "path", "length 0");
  ExpectInvalid(
      [&] {
        HumanLikeness(field, {Eigen::Vector2d::Zero(), Eigen::Vector2d(std::nan(""), 0)});
      },
      "path[1]");
  ExpectInvalid([&] { Misalignment(field, Eigen::Vector2d::Zero(), Eigen::Vector3d::Ones()); }, "v");
  ExpectInvalid([&] { Misalignment(field, Eigen::Vector2d::Zero(), Eigen::Vector2d::Zero()); }, "v",
                "nonzero");
}

// ---- upstream criterion ----------------------------------------------------------------------

class Constant2d : public VectorField {
 public:
  Eigen::VectorXd At(const Eigen::VectorXd&) const override { return Eigen::Vector2d(1.0, 0.5); }
};

class Rotation2d : public VectorField {
 public:
  Eigen::VectorXd At(const Eigen::VectorXd& q) const override { return Eigen::Vector2d(-q(1), q(0)); }
};

class WrongSize : public VectorField {
 public:
  Eigen::VectorXd At(const Eigen::VectorXd&) const override { return Eigen::Vector3d::Ones(); }
};

TEST(UpstreamTest, ZeroAlongTheFieldPositiveAgainstIt) {
  const Constant2d field;
  const Eigen::Vector2d f(1.0, 0.5);
  const std::vector<Eigen::VectorXd> along = Line(Eigen::Vector2d(0.1, 0.2), 0.05 * f, 12);
  EXPECT_NEAR(UpstreamCriterion(field, along), 0.0, 1e-14);
  const std::vector<Eigen::VectorXd> against = Line(Eigen::Vector2d(0.1, 0.2), -0.05 * f, 12);
  const double length = 12 * 0.05 * f.norm();
  EXPECT_NEAR(UpstreamCriterion(field, against), 2.0 * f.norm() * length,
              1e-12);  // |f| + |f| per unit length
  const std::vector<Eigen::VectorXd> across =
      Line(Eigen::Vector2d(0, 0), 0.05 * Eigen::Vector2d(-0.5, 1.0), 12);
  EXPECT_NEAR(UpstreamCriterion(field, across), f.norm() * 12 * 0.05 * f.norm(), 1e-12);
}

TEST(UpstreamTest, CircleAlongARotationalFieldConvergesToZero) {
  const Rotation2d field;
  auto circle = [](int segments, double sense) {
    std::vector<Eigen::VectorXd> path;
    for (int i = 0; i <= segments; ++i) {
      const double a = sense * kTwoPi * i / segments;
      path.push_back(Eigen::Vector2d(std::cos(a), std::sin(a)));
    }
    return path;
  };
  const double coarse = UpstreamCriterion(field, circle(16, 1.0));
  const double fine = UpstreamCriterion(field, circle(256, 1.0));
  EXPECT_GT(coarse, fine);
  EXPECT_LT(fine, 1e-3);
  EXPECT_NEAR(UpstreamCriterion(field, circle(256, -1.0)), 2.0 * kTwoPi,
              2e-3);  // against: 2|f| over length ~2π
}

TEST(UpstreamTest, BadInputNamesTheField) {
  const Constant2d field;
  const WrongSize wrong;
  const std::vector<Eigen::VectorXd> path = {Eigen::Vector2d::Zero(), Eigen::Vector2d::Ones()};
  ExpectInvalid([&] { UpstreamCriterion(wrong, path); }, "field", "expected 2 values, got 3");
  ExpectInvalid([&] { UpstreamCriterion(field, path, UpstreamParams{0.0}); }, "resolution");
  ExpectInvalid([&] { UpstreamCriterion(field, {Eigen::Vector2d::Zero()}); }, "path");
  ExpectInvalid(
      [&] {
        UpstreamCriterion(field, {Eigen::Vector2d::Zero(), Eigen::Vector3d::Zero()});
      },
      "path[1]");
}

}  // namespace
}  // namespace synergos::synergy
