#include "core/synergy/human_likeness.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "core/common/angles.h"
#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {
namespace {

void CheckBasisShape(const SynergyBasis& basis) {
  const Eigen::Index n = basis.mean.size();
  if (n < 1) throw InvalidArgument("basis.mean", "expected at least 1 coordinate, got 0");
  if (basis.covariance.rows() != n || basis.covariance.cols() != n) {
    throw InvalidArgument("basis.covariance", "expected " + std::to_string(n) + "x" + std::to_string(n) +
                                                  ", got " + std::to_string(basis.covariance.rows()) + "x" +
                                                  std::to_string(basis.covariance.cols()));
  }
  if (basis.axes.rows() != n || basis.axes.cols() != n) {
    throw InvalidArgument("basis.axes", "expected " + std::to_string(n) + "x" + std::to_string(n) + ", got " +
                                            std::to_string(basis.axes.rows()) + "x" +
                                            std::to_string(basis.axes.cols()));
  }
  RequireSize(basis.sigma.size(), n, "basis.sigma");
}

}  // namespace

double Misalignment(const SynergyBasis* basis, const Eigen::VectorXd& v, const HumanLikenessParams& params) {
  if (basis == nullptr) return 1.0;  // Algorithm 1, lines 2-3
  CheckBasisShape(*basis);
  const Eigen::Index n = basis->mean.size();
  RequireSize(v.size(), n, "v");
  RequireFinite(v, "v");
  const double v_norm = v.norm();
  if (!(v_norm > 0.0))
    throw InvalidArgument("v", "expected a nonzero advance direction, got the zero vector");
  if (!(params.regularisation >= 0.0) || !std::isfinite(params.regularisation)) {
    throw InvalidArgument("regularisation",
                          "expected a finite value >= 0, got " + std::to_string(params.regularisation));
  }
  const Eigen::VectorXd& mu = basis->mean;
  const Eigen::MatrixXd& cov = basis->covariance;
  const double mu_mu = mu.squaredNorm();
  const double v_mu = v.dot(mu);

  // Eq 3.33: ρ = 1 - erf(μ·μ / sqrt(2 μᵀΣμ)), twice P(μ·x < 0) of Eq 3.32.
  double rho = 1.0;
  if (mu_mu > 0.0) {
    const double spread = mu.dot(cov * mu);
    rho = spread > 0.0 ? 1.0 - std::erf(mu_mu / std::sqrt(2.0 * spread)) : 0.0;
  }

  // Eq 3.30: Φ_μ = sgn(v·μ) exp(-½ (w - μ)ᵀ Σ^-1 (w - μ)), w = (μ·μ / v·μ) v. Σ^-1 through the
  // eigen-decomposition, Σ^-1 = U diag(1 / (σ² + ε)) Uᵀ, avoiding a factorisation per call.
  double phi_mu = 0.0;
  if (mu_mu > 0.0 && v_mu != 0.0) {
    const double eps = params.regularisation * cov.trace() / static_cast<double>(n);
    const Eigen::VectorXd e = (mu_mu / v_mu) * v - mu;
    const Eigen::VectorXd c = basis->axes.transpose() * e;
    double quad = 0.0;
    for (Eigen::Index j = 0; j < n; ++j) {
      const double var = basis->sigma(j) * basis->sigma(j) + eps;
      if (var > 0.0) {
        quad += c(j) * c(j) / var;
      } else if (c(j) != 0.0) {
        quad = std::numeric_limits<double>::infinity();
        break;
      }
    }
    phi_mu = std::copysign(std::exp(-0.5 * quad), v_mu);
  }

  // Eq 3.31: Φ_Σ = 2 v̂ᵀΣv̂ / u_1ᵀΣu_1 - 1, with u_1ᵀΣu_1 = σ_1².
  double phi_sigma = 0.0;
  const double top = basis->sigma(0) * basis->sigma(0);
  if (top > 0.0) {
    const Eigen::VectorXd v_hat = v / v_norm;
    const double ratio = std::clamp(v_hat.dot(cov * v_hat) / top, 0.0, 1.0);
    phi_sigma = 2.0 * ratio - 1.0;
  }

  // Eq 3.29.
  const double alignment = std::clamp((1.0 - rho) * phi_mu + rho * phi_sigma, -1.0, 1.0);
  return std::acos(alignment) / kPi;
}

double Misalignment(const FirstOrderField& field, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                    const HumanLikenessParams& params) {
  return Misalignment(field.BasisAt(q), v, params);
}

double HumanLikeness(const FirstOrderField& field, const std::vector<Eigen::VectorXd>& path,
                     const HumanLikenessParams& params) {
  if (path.size() < 2) {
    throw InvalidArgument("path", "expected at least 2 configurations, got " + std::to_string(path.size()));
  }
  const Eigen::Index n = path[0].size();
  if (n < 1) throw InvalidArgument("path", "expected configurations of at least 1 coordinate, got 0");
  if (!params.continuous.empty() && static_cast<Eigen::Index>(params.continuous.size()) != n) {
    throw InvalidArgument("continuous", "expected 0 or " + std::to_string(n) + " flags, got " +
                                            std::to_string(params.continuous.size()));
  }
  for (size_t i = 0; i < path.size(); ++i) {
    RequireSize(path[i].size(), n, "path[" + std::to_string(i) + "]");
    RequireFinite(path[i], "path[" + std::to_string(i) + "]");
  }
  std::vector<Eigen::VectorXd> steps(path.size() - 1);
  std::vector<double> lengths(steps.size());
  double total = 0.0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    steps[i] = path[i + 1] - path[i];
    for (Eigen::Index j = 0; j < n && !params.continuous.empty(); ++j) {
      if (params.continuous[j]) steps[i](j) = WrapToPi(steps[i](j));
    }
    lengths[i] = steps[i].norm();
    total += lengths[i];
  }
  if (!(total > 0.0)) throw InvalidArgument("path", "expected a path of positive length, got length 0");
  double misaligned = 0.0;
  for (size_t i = 0; i < steps.size(); ++i) {
    if (lengths[i] == 0.0) continue;
    misaligned += Misalignment(field.BasisAt(path[i]), steps[i], params) * lengths[i];  // Eq 3.34
  }
  return std::clamp(1.0 - misaligned / total, 0.0, 1.0);
}

}  // namespace synergos::synergy
