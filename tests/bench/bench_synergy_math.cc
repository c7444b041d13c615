// synergos-bench synergy: PCA, task likeness and human-likeness, each against a baseline measured
// in the same process (tree building is in the "synergy-tree" suite).

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <random>
#include <string>
#include <vector>

#include "core/synergy/basis.h"
#include "core/synergy/human_likeness.h"
#include "core/synergy/likeness.h"
#include "tests/bench/bench.h"

namespace synergos::bench {

int RunSynergyTreeBench(const std::vector<std::string>& args);  // bench_synergy_tree.cc

namespace {

using synergy::CoordinateKind;
using synergy::SynergyBasis;

Eigen::MatrixXd Gaussian(int rows, int cols, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::MatrixXd m(rows, cols);
  for (Eigen::Index i = 0; i < m.size(); ++i) m.data()[i] = normal(rng);
  return m;
}

// Correlated samples: Gaussian rows times a fixed random mixing matrix.
Eigen::MatrixXd Samples(int rows, int cols, std::mt19937_64& rng) {
  const Eigen::MatrixXd mixing = Gaussian(cols, cols, rng);
  return Gaussian(rows, cols, rng) * mixing;
}

class ConstantField : public synergy::FirstOrderField {
 public:
  explicit ConstantField(const SynergyBasis* basis) : basis_(basis) {}
  const SynergyBasis* BasisAt(const Eigen::VectorXd&) const override { return basis_; }

 private:
  const SynergyBasis* basis_;
};

int RunSynergyBench(const std::vector<std::string>& args) {
  std::mt19937_64 rng(20240601);
  const int n = 47;
  const std::vector<CoordinateKind> kinds(n, CoordinateKind::kLinear);

  // PCA of 10,000 x 47 samples; baseline: the plain sample covariance of the same data.
  const Eigen::MatrixXd samples = Samples(10000, n, rng);
  const double pca =
      MedianSecondsPerCall([&] { DoNotOptimize(synergy::ComputeBasis(samples, kinds).sigma(0)); }, 5);
  const double covariance = MedianSecondsPerCall(
      [&] {
        const Eigen::MatrixXd centered = samples.rowwise() - samples.colwise().mean();
        const Eigen::MatrixXd cov = (centered.transpose() * centered) / double(samples.rows() - 1);
        DoNotOptimize(cov(0, 0));
      },
      5);
  Metric("pca_10000x47_ms", pca * 1e3, "ms");
  Metric("pca_over_covariance_ratio", pca / covariance);

  // L between two 47-D bases; baseline: one Cholesky factorisation of a 47 x 47 SPD matrix.
  const SynergyBasis a = synergy::ComputeBasis(Samples(2000, n, rng), kinds);
  const SynergyBasis b = synergy::ComputeBasis(Samples(2000, n, rng), kinds);
  const double likeness = MedianSecondsPerCall([&] { DoNotOptimize(synergy::TaskLikeness(a, b)); }, 2000);
  const Eigen::MatrixXd spd = a.covariance + b.covariance;
  const double cholesky = MedianSecondsPerCall(
      [&] {
        const Eigen::LLT<Eigen::MatrixXd> llt(spd);
        DoNotOptimize(llt.matrixLLT()(n - 1, n - 1));
      },
      2000);
  Metric("likeness_47d_us", likeness * 1e6, "us");
  Metric("likeness_over_cholesky_ratio", likeness / cholesky);

  // H of a 1,000-segment 47-D path against a field with one basis; baseline: one 47 x 47
  // matrix-vector product per segment (the least work Eq 3.30-3.31 need).
  const SynergyBasis velocity = synergy::ComputeFirstOrderBasis(Samples(2000, n, rng));
  const ConstantField field(&velocity);
  std::vector<Eigen::VectorXd> path(1001);
  path[0] = Eigen::VectorXd::Zero(n);
  const Eigen::MatrixXd steps = 0.01 * Gaussian(1000, n, rng);
  for (int i = 0; i < 1000; ++i) path[i + 1] = path[i] + steps.row(i).transpose();
  const double human = MedianSecondsPerCall([&] { DoNotOptimize(synergy::HumanLikeness(field, path)); }, 20);
  const double matvec = MedianSecondsPerCall(
      [&] {
        double sum = 0.0;
        for (int i = 0; i < 1000; ++i)
          sum += steps.row(i).dot(velocity.covariance * steps.row(i).transpose());
        DoNotOptimize(sum);
      },
      20);
  Metric("human_likeness_1000_segments_ms", human * 1e3, "ms");
  Metric("human_likeness_over_matvec_ratio", human / matvec);
  // The tree build on 50,000 samples belongs to the same figures (bench_synergy_tree.cc).
  return RunSynergyTreeBench(args);
}

}  // namespace

SYNERGOS_BENCH_SUITE("synergy", "PCA, likeness, human-likeness, synergy tree", RunSynergyBench);

}  // namespace synergos::bench
