// Synergy tree (Algorithm 8, Eq 4.10), Cartesian sector tree (Algorithm 11) and phase detection
// (Section 5.2.2) on synthetic data with a known answer.

#include "core/synergy/synergy_tree.h"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "core/common/error.h"
#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/phase.h"
#include "core/synergy/sector_tree.h"

namespace synergos::synergy {
namespace {

// Configurations uniform in [-1, 1] x [-0.6, 0.6]; velocities along `dir_low` (mean `mean_low`)
// where q(axis) < threshold and along `dir_high` (mean `mean_high`) elsewhere, plus small noise.
struct TwoRegionData {
  Eigen::MatrixXd q, v;
};

TwoRegionData MakeTwoRegions(int count, int axis, double threshold, Eigen::Vector2d dir_low,
                             Eigen::Vector2d dir_high, double mean_low = 0.0, double mean_high = 0.0,
                             unsigned seed = 7) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(-1.0, 1.0), uy(-0.6, 0.6);
  std::normal_distribution<double> speed(0.0, 0.5), noise(0.0, 0.02);
  dir_low.normalize();
  dir_high.normalize();
  TwoRegionData d{Eigen::MatrixXd(count, 2), Eigen::MatrixXd(count, 2)};
  for (int i = 0; i < count; ++i) {
    d.q(i, 0) = ux(rng);
    d.q(i, 1) = uy(rng);
    const bool low = d.q(i, axis) < threshold;
    const double a = speed(rng) + (low ? mean_low : mean_high);
    const Eigen::Vector2d v = a * (low ? dir_low : dir_high) + Eigen::Vector2d(noise(rng), noise(rng));
    d.v.row(i) = v.transpose();
  }
  return d;
}

SynergyBox BoxOf(const Eigen::MatrixXd& q) {
  return SynergyBox(
      ComputeBasis(q, std::vector<CoordinateKind>(static_cast<size_t>(q.cols()), CoordinateKind::kAngular)));
}

double AbsCos(const Eigen::VectorXd& a, const Eigen::VectorXd& b) {
  return std::abs(a.dot(b)) / (a.norm() * b.norm());
}

// Squared distance from box coordinates z to a leaf cell.
double CellDistance2(const SynergyTree& tree, int leaf, const Eigen::VectorXd& z) {
  const Eigen::ArrayXd below = (tree.LeafLower(leaf) - z).array().max(0.0);
  const Eigen::ArrayXd above = (z - tree.LeafUpper(leaf)).array().max(0.0);
  return (below + above).square().sum();
}

TEST(SynergyTree, RecoversSplitBetweenVelocityCorrelationsAlongFirstAxis) {
  const TwoRegionData d = MakeTwoRegions(6000, 0, 0.0, {1, 1}, {1, -1});
  const SynergyBox box = BoxOf(d.q);
  ASSERT_EQ(box.dimension(), 2);
  SynergyTreeParams params;
  params.min_samples = 400;
  const SynergyTree tree = BuildSynergyTree(d.q, d.v, box, params);

  const TreeNode& root = tree.parts().nodes.front();
  ASSERT_FALSE(root.is_leaf());
  // Box axis 0 is ±x (the larger spread); its coordinate is x - μ_x.
  ASSERT_GT(std::abs(box.axes()(0, root.axis)), 0.99) << "root split on axis " << root.axis;
  const double split_x = box.mean()(0) + root.value * box.axes()(0, root.axis);
  EXPECT_NEAR(split_x, 0.0, 0.1);

  const Eigen::Vector2d diag(1, 1), anti(1, -1);
  for (double x : {-0.8, -0.4, -0.15}) {
    const SynergyBasis& b = tree.LeafBasis(tree.LeafIndexAt(Eigen::Vector2d(x, 0.1)));
    EXPECT_GT(AbsCos(b.axes.col(0), diag), 0.98) << "x = " << x;
  }
  for (double x : {0.15, 0.4, 0.8}) {
    const SynergyBasis& b = tree.LeafBasis(tree.LeafIndexAt(Eigen::Vector2d(x, -0.2)));
    EXPECT_GT(AbsCos(b.axes.col(0), anti), 0.98) << "x = " << x;
  }
}

TEST(SynergyTree, RecoversSplitAlongSecondAxis) {
  const TwoRegionData d = MakeTwoRegions(6000, 1, 0.2, {1, 0}, {0, 1});
  const SynergyBox box = BoxOf(d.q);
  SynergyTreeParams params;
  params.min_samples = 400;
  const SynergyTree tree = BuildSynergyTree(d.q, d.v, box, params);
  const TreeNode& root = tree.parts().nodes.front();
  ASSERT_FALSE(root.is_leaf());
  ASSERT_GT(std::abs(box.axes()(1, root.axis)), 0.99) << "root split on axis " << root.axis;
  const double split_y = box.mean()(1) + root.value * box.axes()(1, root.axis);
  EXPECT_NEAR(split_y, 0.2, 0.08);
  EXPECT_GT(AbsCos(tree.BasisAt(Eigen::Vector2d(0.3, -0.4))->axes.col(0), Eigen::Vector2d(1, 0)), 0.98);
  EXPECT_GT(AbsCos(tree.BasisAt(Eigen::Vector2d(-0.3, 0.5))->axes.col(0), Eigen::Vector2d(0, 1)), 0.98);
}

TEST(SynergyTree, FieldFollowsFirstSynergyOrientedByMeanVelocity) {
  const TwoRegionData d = MakeTwoRegions(6000, 0, 0.0, {1, 1}, {1, -1}, 1.0, -1.0);
  SynergyTreeParams params;
  params.min_samples = 400;
  const SynergyTree tree = BuildSynergyTree(d.q, d.v, BoxOf(d.q), params);
  const VectorField& field = tree;
  const FirstOrderField& fos = tree;
  const Eigen::Vector2d left(-0.5, 0.0), right(0.5, 0.0);
  EXPECT_EQ(tree.LeafFieldRank(tree.LeafIndexAt(left)), 1);
  const Eigen::VectorXd fl = field.At(left), fr = field.At(right);
  EXPECT_GT(fl.dot(Eigen::Vector2d(1, 1)) / (fl.norm() * std::sqrt(2.0)), 0.98);    // along +(1, 1)
  EXPECT_LT(fr.dot(Eigen::Vector2d(1, -1)) / (fr.norm() * std::sqrt(2.0)), -0.98);  // along -(1, -1)
  EXPECT_NEAR(fl.norm(), 0.5, 0.05);  // σ_1 of the speed distribution
  ASSERT_NE(fos.BasisAt(left), nullptr);
  std::mt19937_64 rng(3);
  for (int i = 0; i < 20; ++i) EXPECT_GE(tree.SampleVelocity(left, rng).dot(fl), 0.0);
}

TEST(SynergyTree, OutsideBoxLookupReturnsClosestCell) {
  const TwoRegionData d = MakeTwoRegions(6000, 0, 0.0, {1, 1}, {1, -1});
  const SynergyBox box = BoxOf(d.q);
  SynergyTreeParams params;
  params.min_samples = 200;
  const SynergyTree tree = BuildSynergyTree(d.q, d.v, box, params);
  ASSERT_GT(tree.num_leaves(), 2);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> far(-6.0, 6.0);
  int outside = 0;
  for (int i = 0; i < 500; ++i) {
    const Eigen::Vector2d q(far(rng), far(rng));
    const Eigen::VectorXd z = box.ToBoxCoordinates(q);
    if (!box.ContainsProjection(q)) ++outside;
    double best = std::numeric_limits<double>::infinity();
    for (int leaf = 0; leaf < tree.num_leaves(); ++leaf) best = std::min(best, CellDistance2(tree, leaf, z));
    EXPECT_NEAR(CellDistance2(tree, tree.LeafIndexAt(q), z), best, 1e-12) << "q = " << q.transpose();
  }
  EXPECT_GT(outside, 300);
  // Far to the left of B the cell is a left one: the (1, 1) correlation.
  EXPECT_GT(AbsCos(tree.BasisAt(Eigen::Vector2d(-50.0, 0.0))->axes.col(0), Eigen::Vector2d(1, 1)), 0.98);
}

TEST(SynergyTree, AspectRatioRuleIsEnforced) {
  const TwoRegionData d = MakeTwoRegions(8000, 0, 0.0, {1, 1}, {1, -1});
  const SynergyBox box = BoxOf(d.q);
  SynergyTreeParams params;
  params.min_samples = 50;
  const SynergyTree tree = BuildSynergyTree(d.q, d.v, box, params);
  ASSERT_GT(tree.num_leaves(), 4);
  for (int leaf = 0; leaf < tree.num_leaves(); ++leaf) EXPECT_LE(tree.LeafAspectRatio(leaf), 5.0 + 1e-9);
  // Any split of the (normalised) square root cell has a child of ratio >= 2.
  params.max_aspect_ratio = 1.9;
  EXPECT_EQ(BuildSynergyTree(d.q, d.v, box, params).num_leaves(), 1);
}

TEST(SynergyTree, MinSamplesRuleIsEnforced) {
  const TwoRegionData d = MakeTwoRegions(4000, 0, 0.0, {1, 1}, {1, -1});
  const SynergyBox box = BoxOf(d.q);
  SynergyTreeParams params;
  params.min_samples = 300;
  const SynergyTree tree = BuildSynergyTree(d.q, d.v, box, params);
  ASSERT_GT(tree.num_leaves(), 1);
  int total = 0;
  for (int leaf = 0; leaf < tree.num_leaves(); ++leaf) {
    EXPECT_GE(tree.LeafBasis(leaf).num_samples, 300);
    total += tree.LeafBasis(leaf).num_samples;
  }
  EXPECT_EQ(total, 4000);
  params.min_samples = 2001;
  EXPECT_EQ(BuildSynergyTree(d.q, d.v, box, params).num_leaves(), 1);
}

TEST(SynergyTree, RejectsBadInput) {
  const TwoRegionData d = MakeTwoRegions(500, 0, 0.0, {1, 1}, {1, -1});
  const SynergyBox box = BoxOf(d.q);
  Eigen::MatrixXd v = d.v;
  v(3, 1) = std::nan("");
  EXPECT_THROW(BuildSynergyTree(d.q, v, box), InvalidArgument);
  EXPECT_THROW(BuildSynergyTree(d.q, d.v.topRows(10), box), InvalidArgument);
  SynergyTreeParams bad;
  bad.min_samples = 1;
  EXPECT_THROW(BuildSynergyTree(d.q, d.v, box, bad), InvalidArgument);
  const SynergyTree tree = BuildSynergyTree(d.q, d.v, box);
  try {
    tree.LeafIndexAt(Eigen::Vector3d(0, 0, 0));
    FAIL() << "expected InvalidArgument";
  } catch (const InvalidArgument& e) {
    EXPECT_EQ(e.field(), "q");
    EXPECT_NE(std::string(e.what()).find("expected 2 values, got 3"), std::string::npos) << e.what();
  }
  // Parts that do not form a tree are refused.
  SynergyTreeParts parts = tree.parts();
  parts.nodes.front().leaf = 5;
  EXPECT_THROW(SynergyTree{parts}, InvalidArgument);
}

// ---- Cartesian sector tree ----------------------------------------------------------------------

struct SectorData {
  Eigen::MatrixXd xy, theta;
};

// Base positions with ρ in [0.5, 3] m, φ in [-π/2, π/2]; θ (3 joints) drawn from one Gaussian where
// `low(ρ, φ)` holds and from another elsewhere.
template <typename Pred>
SectorData MakeSectors(int count, Pred low, unsigned seed = 5) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> rho(0.5, 3.0), phi(-M_PI / 2, M_PI / 2);
  std::normal_distribution<double> g(0.0, 1.0);
  SectorData d{Eigen::MatrixXd(count, 2), Eigen::MatrixXd(count, 3)};
  for (int i = 0; i < count; ++i) {
    const double r = rho(rng), p = phi(rng);
    d.xy.row(i) << r * std::cos(p), r * std::sin(p);
    if (low(r, p)) {
      d.theta.row(i) << 0.2 + 0.3 * g(rng), -0.5 + 0.05 * g(rng), 1.0 + 0.1 * g(rng);
    } else {
      const double a = g(rng);
      d.theta.row(i) << 0.8 + 0.05 * g(rng), 0.3 + 0.4 * a, 1.2 + 0.4 * a + 0.02 * g(rng);
    }
  }
  return d;
}

const std::vector<CoordinateKind> kAngular3(3, CoordinateKind::kAngular);

TEST(SectorTree, SplitsAtKnownRadius) {
  const SectorData d = MakeSectors(20000, [](double r, double) { return r < 1.5; });
  SectorTreeParams params;
  params.min_samples = 2000;
  const SectorTree tree = BuildSectorTree(d.xy, d.theta, kAngular3, params);
  const TreeNode& root = tree.parts().nodes.front();
  ASSERT_FALSE(root.is_leaf());
  EXPECT_EQ(root.axis, static_cast<int>(SectorAxis::kRho));
  EXPECT_NEAR(root.value, 1.5, 0.1);
  EXPECT_NEAR(tree.BasisAt(Eigen::Vector2d(1.0, 0.0)).mean(0), 0.2, 0.05);
  EXPECT_NEAR(tree.BasisAt(Eigen::Vector2d(0.0, 2.5)).mean(0), 0.8, 0.05);
  for (int leaf = 0; leaf < tree.num_leaves(); ++leaf) EXPECT_GE(tree.LeafBasis(leaf).num_samples, 2000);
}

TEST(SectorTree, SplitsAtKnownAzimuthAndLooksUpOutside) {
  const SectorData d = MakeSectors(20000, [](double, double p) { return p < 0.3; });
  SectorTreeParams params;
  params.min_samples = 2000;
  const SectorTree tree = BuildSectorTree(d.xy, d.theta, kAngular3, params);
  const TreeNode& root = tree.parts().nodes.front();
  ASSERT_FALSE(root.is_leaf());
  EXPECT_EQ(root.axis, static_cast<int>(SectorAxis::kPhi));
  EXPECT_NEAR(root.value, 0.3, 0.1);
  // Root sector: the samples' half plane in front of the table.
  EXPECT_NEAR(tree.parts().root.phi_min, -M_PI / 2, 0.01);
  EXPECT_NEAR(tree.parts().root.phi_max, M_PI / 2, 0.01);
  // Behind the table (in the angular gap) the nearer end decides; far away, the radius clamps.
  EXPECT_NEAR(tree.BasisAt(Eigen::Vector2d(-1.0, -0.2)).mean(0), 0.2, 0.05);  // φ ≈ -π + 0.2, nearer -π/2
  EXPECT_NEAR(tree.BasisAt(Eigen::Vector2d(-1.0, 0.2)).mean(0), 0.8, 0.05);   // φ ≈ π - 0.2, nearer π/2
  EXPECT_NEAR(tree.BasisAt(Eigen::Vector2d(40.0, -10.0)).mean(0), 0.2, 0.05);
  // The table frame transform: a table at (2, 1) turned by 90° sees a world base at (2, 3) in front.
  const Eigen::Vector2d local = BaseInTableFrame(Eigen::Vector2d(2, 3), Eigen::Vector3d(2, 1, M_PI / 2));
  EXPECT_NEAR(local.x(), 2.0, 1e-12);
  EXPECT_NEAR(local.y(), 0.0, 1e-12);
}

TEST(SectorTree, MinSamplesRuleIsEnforced) {
  const SectorData d = MakeSectors(6000, [](double r, double) { return r < 1.5; });
  SectorTreeParams params;  // thesis default: 5000 per child, more than half of the samples
  EXPECT_EQ(BuildSectorTree(d.xy, d.theta, kAngular3, params).num_leaves(), 1);
  EXPECT_THROW(BuildSectorTree(d.xy.leftCols(1), d.theta, kAngular3, params), InvalidArgument);
}

// ---- phase detection ----------------------------------------------------------------------------

TEST(PhaseDetection, RecoversKnownSwitchTime) {
  const int count = 240, switch_index = 150;
  const double dt = 0.02;
  std::mt19937_64 rng(21);
  std::normal_distribution<double> noise(0.0, 0.01);
  Eigen::VectorXd t(count);
  Eigen::MatrixXd q(count, 4);
  for (int i = 0; i < count; ++i) {
    t(i) = 0.5 + i * dt;
    const double s = static_cast<double>(i) / count;
    if (i < switch_index) {  // pre-grasp: the hand opens, all joints together
      q.row(i) << 0.1 + 0.3 * s, 0.2 + 0.3 * s, 0.1 + 0.25 * s, 0.3 * s;
    } else {  // grasp: the fingers close, each its own way
      const double u = static_cast<double>(i - switch_index) / (count - switch_index);
      q.row(i) << 0.5 + 0.6 * u, 0.4 - 0.2 * u, 0.9 + 0.1 * u, 0.1 + 0.8 * u;
    }
    for (int j = 0; j < 4; ++j) q(i, j) += noise(rng);
  }
  const PhaseSplit split =
      DetectPhaseTransition(t, q, std::vector<CoordinateKind>(4, CoordinateKind::kAngular));
  EXPECT_NEAR(split.split_index, switch_index, 3);
  const double expected_time = 0.5 + (switch_index - 0.5) * dt;
  EXPECT_NEAR(split.transition_time, expected_time, 3 * dt);
  EXPECT_EQ(split.num_samples, count);
  EXPECT_LT(split.likeness, 0.5);
}

TEST(PhaseDetection, RespectsMinimumSamplesAndRejectsBadTimes) {
  Eigen::VectorXd t = Eigen::VectorXd::LinSpaced(40, 0.0, 0.39);
  Eigen::MatrixXd q = Eigen::MatrixXd::Random(40, 2);
  q.topRows(3).array() += 5.0;  // the most different split (at 3) is below the minimum of 10
  const PhaseSplit split =
      DetectPhaseTransition(t, q, std::vector<CoordinateKind>(2, CoordinateKind::kLinear));
  EXPECT_GE(split.split_index, 10);
  EXPECT_LE(split.split_index, 30);
  t(7) = t(6);
  EXPECT_THROW(DetectPhaseTransition(t, q, std::vector<CoordinateKind>(2, CoordinateKind::kLinear)),
               InvalidArgument);
  PhaseDetectionParams p;
  p.min_samples_per_phase = 21;
  t = Eigen::VectorXd::LinSpaced(40, 0.0, 0.39);
  EXPECT_THROW(DetectPhaseTransition(t, q, std::vector<CoordinateKind>(2, CoordinateKind::kLinear), p),
               InvalidArgument);
}

}  // namespace
}  // namespace synergos::synergy
