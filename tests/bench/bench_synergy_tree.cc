// synergos-bench synergy-tree: build time of a synergy tree (Algorithm 8) on 50,000 samples of a
// 12-coordinate group (a dual-arm size), its lookup time, and the build time as a multiple of one
// PCA (ComputeFirstOrderBasis) of the same velocity samples, measured in the same process.

#include <Eigen/QR>
#include <chrono>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "core/synergy/basis.h"
#include "core/synergy/box.h"
#include "core/synergy/synergy_tree.h"
#include "tests/bench/bench.h"

namespace synergos::bench {
namespace {

using synergy::CoordinateKind;

struct Samples {
  Eigen::MatrixXd q, v;
};

// Configurations: a Gaussian with decaying spread along random orthonormal directions. Velocities:
// mostly along one of three directions, chosen by the configuration's first principal coordinate.
Samples MakeSamples(int count, int n, unsigned seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  Eigen::MatrixXd random(n, n);
  for (int i = 0; i < random.size(); ++i) random.data()[i] = g(rng);
  const Eigen::MatrixXd rotation = Eigen::HouseholderQR<Eigen::MatrixXd>(random).householderQ();
  Eigen::MatrixXd directions(n, 3);
  for (int i = 0; i < directions.size(); ++i) directions.data()[i] = g(rng);
  directions.colwise().normalize();
  Samples s{Eigen::MatrixXd(count, n), Eigen::MatrixXd(count, n)};
  for (int r = 0; r < count; ++r) {
    Eigen::VectorXd z(n);
    for (int j = 0; j < n; ++j) z(j) = g(rng) * std::pow(0.6, j);
    s.q.row(r) = (rotation * z).transpose();
    const int region = z(0) < -0.4 ? 0 : (z(0) < 0.4 ? 1 : 2);
    Eigen::VectorXd v = (0.5 * g(rng)) * directions.col(region);
    for (int j = 0; j < n; ++j) v(j) += 0.05 * g(rng);
    s.v.row(r) = v.transpose();
  }
  return s;
}

}  // namespace

int RunSynergyTreeBench(const std::vector<std::string>& args) {
  const int count = 50000, n = 12;
  const Samples s = MakeSamples(count, n, 42);
  const synergy::SynergyBox box(
      synergy::ComputeBasis(s.q, std::vector<CoordinateKind>(n, CoordinateKind::kAngular)));

  int leaves = 0, depth = 0;
  const double build_s = MedianSecondsPerCall(
      [&] {
        const synergy::SynergyTree tree = synergy::BuildSynergyTree(s.q, s.v, box);
        leaves = tree.num_leaves();
        depth = tree.depth();
        DoNotOptimize(leaves);
      },
      1, 3);
  const double pca_s = MedianSecondsPerCall(
      [&] {
        const synergy::SynergyBasis b = synergy::ComputeFirstOrderBasis(s.v);
        DoNotOptimize(b.sigma(0));
      },
      3, 5);

  const synergy::SynergyTree tree = synergy::BuildSynergyTree(s.q, s.v, box);
  std::vector<Eigen::VectorXd> queries;
  for (int i = 0; i < 1024; ++i) queries.push_back(s.q.row((i * 7919) % count).transpose());
  size_t next = 0;
  long sink = 0;
  const double lookup_s = MedianSecondsPerCall(
      [&] {
        sink += tree.LeafIndexAt(queries[next]);
        next = (next + 1) & 1023;
      },
      200000, 5);
  DoNotOptimize(sink);
  // Baseline for the lookup: one n-vector dot product per tree level, the floor of a kd descent.
  const Eigen::VectorXd u = box.axes().col(0);
  double dot_sink = 0.0;
  const double dot_s = MedianSecondsPerCall(
      [&] {
        dot_sink += u.dot(queries[next] - box.mean());
        next = (next + 1) & 1023;
      },
      200000, 5);
  DoNotOptimize(dot_sink);

  Metric("tree_samples", count);
  Metric("tree_dimension", n);
  Metric("tree_box_dimension", box.dimension());
  Metric("tree_leaves", leaves);
  Metric("tree_depth", depth);
  Metric("tree_build_50000_ms", build_s * 1e3, "ms");
  Metric("pca_50000_ms", pca_s * 1e3, "ms");
  Metric("tree_build_over_pca", build_s / pca_s);
  Metric("tree_lookup_ns", lookup_s * 1e9, "ns");
  Metric("tree_lookup_over_depth_dots", lookup_s / (dot_s * std::max(1, depth)));
  return 0;
}

SYNERGOS_BENCH_SUITE("synergy-tree", "synergy tree build and lookup", RunSynergyTreeBench);

}  // namespace synergos::bench
