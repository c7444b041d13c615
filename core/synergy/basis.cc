#include "core/synergy/basis.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {
namespace {

SynergyBasis ComputeBasisImpl(const Eigen::MatrixXd& samples, const std::vector<CoordinateKind>& kinds,
                              const std::string& field) {
  const Eigen::Index n = samples.cols();
  const Eigen::Index count = samples.rows();
  if (n < 1) throw InvalidArgument(field, "expected at least 1 column (coordinate), got 0");
  if (count < 2) {
    throw InvalidArgument(
        field, "expected at least 2 samples (rows) to estimate a covariance, got " + std::to_string(count));
  }
  RequireFinite(samples, field);
  if (static_cast<Eigen::Index>(kinds.size()) != n) {
    throw InvalidArgument("kinds", "expected one kind per coordinate (" + std::to_string(n) + "), got " +
                                       std::to_string(kinds.size()));
  }

  SynergyBasis basis;
  basis.mean = samples.colwise().mean().transpose();
  const Eigen::MatrixXd centered = samples.rowwise() - basis.mean.transpose();
  Eigen::MatrixXd cov = Eigen::MatrixXd::Zero(n, n);
  cov.selfadjointView<Eigen::Lower>().rankUpdate(centered.transpose(), 1.0 / static_cast<double>(count - 1));
  basis.covariance = cov.selfadjointView<Eigen::Lower>();

  return BasisFromCovariance(std::move(basis.mean), std::move(basis.covariance), static_cast<int>(count), kinds,
                             true, field);
}

}  // namespace

SynergyBasis BasisFromCovariance(Eigen::VectorXd mean, Eigen::MatrixXd covariance, int num_samples,
                                 const std::vector<CoordinateKind>& kinds, bool with_axes,
                                 const std::string& field) {
  const Eigen::Index n = mean.size();
  SynergyBasis basis;
  basis.mean = std::move(mean);
  basis.covariance = std::move(covariance);
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> solver(
      basis.covariance, with_axes ? Eigen::ComputeEigenvectors : Eigen::EigenvaluesOnly);
  if (solver.info() != Eigen::Success) {
    throw InvalidArgument(
        field, "expected samples whose covariance has an eigen-decomposition; it did not converge");
  }
  // Eigen returns ascending eigenvalues; the basis is sorted by decreasing variance.
  basis.sigma.resize(n);
  if (with_axes) basis.axes.resize(n, n);
  for (Eigen::Index j = 0; j < n; ++j) {
    const Eigen::Index src = n - 1 - j;
    // NOTE: rounding can make the smallest eigenvalues of a PSD matrix slightly negative.
    basis.sigma(j) = std::sqrt(std::max(0.0, solver.eigenvalues()(src)));
    if (!with_axes) continue;
    Eigen::VectorXd u = solver.eigenvectors().col(src);
    Eigen::Index largest = 0;
    for (Eigen::Index i = 1; i < n; ++i) {
      if (std::abs(u(i)) > std::abs(u(largest))) largest = i;  // strict: ties keep the lowest index
    }
    if (u(largest) < 0) u = -u;
    basis.axes.col(j) = u;
  }
  basis.num_samples = num_samples;
  basis.kinds = kinds;
  return basis;
}

SynergyBasis BasisFromMoments(const Eigen::VectorXd& shift, int count, const Eigen::VectorXd& sum,
                              const Eigen::MatrixXd& outer, const std::vector<CoordinateKind>& kinds,
                              bool with_axes) {
  const double c = static_cast<double>(count);
  const Eigen::VectorXd mean_shifted = sum / c;
  Eigen::MatrixXd cov = outer.selfadjointView<Eigen::Lower>();
  cov.noalias() -= c * mean_shifted * mean_shifted.transpose();
  cov /= (c - 1.0);
  return BasisFromCovariance(shift + mean_shifted, 0.5 * (cov + cov.transpose()), count, kinds, with_axes);
}

SynergyBasis ComputeBasis(const Eigen::MatrixXd& samples, const std::vector<CoordinateKind>& kinds) {
  return ComputeBasisImpl(samples, kinds, "samples");
}

SynergyBasis ComputeFirstOrderBasis(const Eigen::MatrixXd& velocities) {
  return ComputeBasisImpl(
      velocities,
      std::vector<CoordinateKind>(static_cast<size_t>(velocities.cols()), CoordinateKind::kLinear),
      "velocities");
}

}  // namespace synergos::synergy
