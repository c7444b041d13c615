// The arithmetic of Table 4.4 and Fig 4.5 (tests/bench/likeness_fit.h).

#include "tests/bench/likeness_fit.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/common/error.h"

namespace synergos::bench {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

TEST(NormalisedTimes, MapsTheFastestToZeroAndTheSlowestToOne) {
  const std::vector<double> t = NormalisedTimes({8.0, 4.0, kNaN, 6.0, 5.0});
  ASSERT_EQ(t.size(), 5u);
  EXPECT_DOUBLE_EQ(t[0], 1.0);
  EXPECT_DOUBLE_EQ(t[1], 0.0);
  EXPECT_TRUE(std::isnan(t[2]));  // a cell without a solved run stays out
  EXPECT_DOUBLE_EQ(t[3], 0.5);
  EXPECT_DOUBLE_EQ(t[4], 0.25);
}

TEST(NormalisedTimes, IsUndefinedWithoutTwoDistinctTimes) {
  for (const std::vector<double>& in :
       {std::vector<double>{3.0, kNaN}, std::vector<double>{2.0, 2.0, kNaN}, std::vector<double>{}}) {
    for (double v : NormalisedTimes(in)) EXPECT_TRUE(std::isnan(v));
  }
}

TEST(FitTimePlane, RecoversAPlaneFromNoisyPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> noise(0.0, 0.01);
  std::vector<double> l, k, t;
  for (int i = 0; i < 40; ++i) {
    l.push_back(u(rng));
    k.push_back(1.0 + std::floor(8.0 * u(rng)));
    t.push_back(0.3 - 0.5 * l.back() + 0.09 * k.back() + noise(rng));
  }
  l.push_back(kNaN);  // ignored
  k.push_back(2.0);
  t.push_back(0.0);
  const PlaneFit f = FitTimePlane(l, k, t);
  ASSERT_TRUE(f.determined);
  EXPECT_EQ(f.points, 40);
  EXPECT_NEAR(f.k0, 0.3, 0.02);
  EXPECT_NEAR(f.k_likeness, -0.5, 0.02);
  EXPECT_NEAR(f.k_dimension, 0.09, 0.005);
  EXPECT_NEAR(f.rms_residual, 0.01, 0.005);
}

TEST(FitTimePlane, ThreePointsAreFittedExactly) {
  const PlaneFit f = FitTimePlane({1.0, 0.0, 0.5}, {2.0, 2.0, 7.0}, {0.0, 0.6, 0.8});
  ASSERT_TRUE(f.determined);
  EXPECT_NEAR(f.k_likeness, -0.6, 1e-12);
  EXPECT_NEAR(f.k0 + f.k_likeness * 0.5 + f.k_dimension * 7.0, 0.8, 1e-12);
  EXPECT_NEAR(f.rms_residual, 0.0, 1e-12);
}

TEST(FitTimePlane, IsNotDeterminedByPointsOnALineOfLAndK) {
  // Every point with the same k: κ0 and κ_k cannot be told apart.
  PlaneFit f = FitTimePlane({0.1, 0.5, 0.9, 0.3}, {4.0, 4.0, 4.0, 4.0}, {0.9, 0.5, 0.1, 0.7});
  EXPECT_FALSE(f.determined);
  EXPECT_EQ(f.points, 4);
  // Two points only.
  f = FitTimePlane({0.1, 0.5}, {2.0, 7.0}, {0.9, 0.5});
  EXPECT_FALSE(f.determined);
  EXPECT_THROW(FitTimePlane({0.1}, {2.0, 3.0}, {0.1}), InvalidArgument);
}

TEST(FitTimePlane, TheThesisTablesGiveItsDirections) {
  // Table 4.2's mean times (none, Assembly, Pouring, Box, Free-movement synergies) of Assembly,
  // Pouring and Box, Table 4.3's likeness and the k of each synergy set (2, 2, 3, 7): the thesis
  // reports κ_L < 0 and κ_k > 0 for the plane of Fig 4.5.
  const double times[3][5] = {{8.293, 4.205, 6.209, 7.342, 6.654},
                              {12.731, 8.466, 4.099, 6.525, 10.300},
                              {14.314, 9.388, 8.323, 4.622, 10.336}};
  const double like[3][4] = {
      {1, 0.1081, 0.0114, 0.6104}, {0.1081, 1, 0.0035, 0.5699}, {0.0114, 0.0035, 1, 0.6829}};
  const double dims[4] = {2, 2, 3, 7};
  std::vector<double> l, k, t;
  for (int a = 0; a < 3; ++a) {
    const std::vector<double> th = NormalisedTimes(std::vector<double>(times[a], times[a] + 5));
    EXPECT_DOUBLE_EQ(th[0], 1.0);      // the slowest: no synergies
    EXPECT_DOUBLE_EQ(th[1 + a], 0.0);  // the fastest: the task's own synergies
    for (int s = 0; s < 4; ++s) {
      l.push_back(like[a][s]);
      k.push_back(dims[s]);
      t.push_back(th[1 + s]);
    }
  }
  const PlaneFit f = FitTimePlane(l, k, t);
  ASSERT_TRUE(f.determined);
  EXPECT_EQ(f.points, 12);
  EXPECT_LT(f.k_likeness, 0.0);
  EXPECT_GT(f.k_dimension, 0.0);
}

TEST(DensifyPath, SplitsEachSegmentIntoStepsOfAtMostTheStep) {
  const std::vector<Eigen::VectorXd> path = {Eigen::Vector2d(0.0, 0.0), Eigen::Vector2d(0.1, -0.05),
                                             Eigen::Vector2d(0.1, -0.05), Eigen::Vector2d(0.1, 0.0)};
  const std::vector<Eigen::VectorXd> d = DensifyPath(path, 0.02);
  // 5 steps, 1 (a repeated state), 3 steps, then the last configuration.
  ASSERT_EQ(d.size(), 10u);
  EXPECT_TRUE(d.front().isApprox(path.front()));
  EXPECT_TRUE(d.back().isApprox(path.back()));
  for (std::size_t i = 0; i + 1 < d.size(); ++i)
    EXPECT_LE((d[i + 1] - d[i]).cwiseAbs().maxCoeff(), 0.02 + 1e-12);
  EXPECT_NEAR(d[1][0], 0.02, 1e-12);
  EXPECT_NEAR(d[1][1], -0.01, 1e-12);
}

TEST(DensifyPath, ContinuousCoordinatesGoTheShorterWay) {
  const std::vector<Eigen::VectorXd> path = {Eigen::Vector2d(3.1, 0.0), Eigen::Vector2d(-3.1, 0.0)};
  const std::vector<Eigen::VectorXd> wrapped = DensifyPath(path, 0.02, {true, false});
  // Δ = 2π − 6.2 ≈ 0.083 rad the shorter way: 5 steps, not 310.
  EXPECT_EQ(wrapped.size(), 6u);
  EXPECT_GT(wrapped[1][0], 3.1);
  EXPECT_EQ(DensifyPath(path, 0.02).size(), 311u);
  EXPECT_THROW(DensifyPath(path, 0.0), InvalidArgument);
  EXPECT_THROW(DensifyPath(path, 0.02, {true}), InvalidArgument);
  EXPECT_TRUE(DensifyPath({}, 0.02).empty());
}

}  // namespace
}  // namespace synergos::bench
