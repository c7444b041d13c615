#include "core/synergy/likeness.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {
namespace {

void CheckBasis(const SynergyBasis& basis, const std::string& field) {
  const Eigen::Index n = basis.mean.size();
  if (n < 1) throw InvalidArgument(field + ".mean", "expected at least 1 coordinate, got 0");
  if (basis.covariance.rows() != n || basis.covariance.cols() != n) {
    throw InvalidArgument(field + ".covariance", "expected " + std::to_string(n) + "x" + std::to_string(n) +
                                                     ", got " + std::to_string(basis.covariance.rows()) +
                                                     "x" + std::to_string(basis.covariance.cols()));
  }
  RequireSize(basis.sigma.size(), n, field + ".sigma");
  RequireSize(static_cast<Eigen::Index>(basis.kinds.size()), n, field + ".kinds");
  RequireFinite(basis.mean, field + ".mean");
  RequireFinite(basis.covariance, field + ".covariance");
  RequireFinite(basis.sigma, field + ".sigma");
}

}  // namespace

double LogTaskLikeness(const SynergyBasis& a, const SynergyBasis& b, const LikenessParams& params) {
  CheckBasis(a, "a");
  CheckBasis(b, "b");
  const Eigen::Index n = a.mean.size();
  if (b.mean.size() != n) {
    throw InvalidArgument("b", "expected a basis of the same dimension as a (" + std::to_string(n) +
                                   "), got " + std::to_string(b.mean.size()));
  }
  for (Eigen::Index j = 0; j < n; ++j) {
    if (a.kinds[j] != b.kinds[j]) {
      throw InvalidArgument(
          "b.kinds", "expected the same coordinate kinds as a, coordinate " + std::to_string(j) + " differs");
    }
  }
  if (!(params.regularisation >= 0.0) || !std::isfinite(params.regularisation)) {
    throw InvalidArgument("regularisation",
                          "expected a finite value >= 0, got " + std::to_string(params.regularisation));
  }

  const double mean_trace = 0.5 * (a.covariance.trace() + b.covariance.trace()) / static_cast<double>(n);
  const double eps = params.regularisation * (mean_trace > 0.0 ? mean_trace : 1.0);

  // Eq 3.16: components of μ_A - μ_B in [-π, π) for angular coordinates.
  Eigen::VectorXd d = a.mean - b.mean;
  for (Eigen::Index j = 0; j < n; ++j) {
    if (a.kinds[j] == CoordinateKind::kAngular) d(j) = WrapToPi(d(j));
  }
  Eigen::MatrixXd sum = a.covariance + b.covariance;
  sum.diagonal().array() += 2.0 * eps;
  const Eigen::LLT<Eigen::MatrixXd> llt(sum);
  if (llt.info() != Eigen::Success) {
    throw InvalidArgument("covariance",
                          "expected positive semi-definite covariances; Σ_A + Σ_B + 2εI is not "
                          "positive definite");
  }
  const Eigen::VectorXd y = llt.matrixL().solve(d);
  const double mahalanobis = y.squaredNorm();  // dᵀ(Σ_A+Σ_B)^-1 d
  const double log_det = 2.0 * llt.matrixLLT().diagonal().array().log().sum();

  // log Φ_AB (Eq 3.16) - log Φ_AB_max (Eq 3.17), the π^(n/2) and (2π)^(n/2) merged into 2^(-n/2).
  double log_bound = 0.0;
  for (Eigen::Index j = 0; j < n; ++j) {
    const double sa = std::sqrt(a.sigma(j) * a.sigma(j) + eps);
    const double sb = std::sqrt(b.sigma(j) * b.sigma(j) + eps);
    log_bound += std::log(sa + sb);
  }
  const double log_l =
      -0.5 * mahalanobis - 0.5 * log_det - 0.5 * static_cast<double>(n) * std::log(2.0) + log_bound;
  // Eq 3.25-3.27 guarantee log L <= 0 when sigma holds the covariance's eigenvalues; rounding of
  // the determinant can exceed it by a few ulps, a larger excess means the fields disagree.
  if (log_l > 1e-6) {
    throw InvalidArgument("sigma",
                          "expected sigma to be the square roots of the covariance eigenvalues "
                          "(sorted decreasing); they give log L = " +
                              std::to_string(log_l) + " > 0");
  }
  return std::min(log_l, 0.0);
}

double TaskLikeness(const SynergyBasis& a, const SynergyBasis& b, const LikenessParams& params) {
  return std::exp(LogTaskLikeness(a, b, params));  // Eq 3.14
}

double TaskLikeness(const SynergyBasis& a, const SynergyBasis& b) {
  return TaskLikeness(a, b, LikenessParams{});
}

}  // namespace synergos::synergy
