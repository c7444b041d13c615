#include "core/synergy/embedding.h"

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <algorithm>
#include <cmath>
#include <random>
#include <string>

#include "core/common/check.h"
#include "core/common/error.h"

namespace synergos::synergy {
namespace {

Eigen::MatrixXd Distances(const Eigen::MatrixXd& x) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd d = Eigen::MatrixXd::Zero(n, n);
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) d(i, j) = d(j, i) = (x.row(i) - x.row(j)).norm();
  }
  return d;
}

double MaxRelativeError(const Eigen::MatrixXd& d, const Eigen::MatrixXd& target) {
  double worst = 0.0;
  for (Eigen::Index i = 0; i < d.rows(); ++i) {
    for (Eigen::Index j = i + 1; j < d.cols(); ++j)
      worst = std::max(worst, std::abs(d(i, j) - target(i, j)) / target(i, j));
  }
  return worst;
}

// F_p(X) = (Σ_{i<j} |r_ij|^p)^(1/p), r_ij = (d_ij - D_ij) / D_ij: a smooth upper bound of the
// maximum relative error that tends to it as p grows. Computed relative to max |r| so that large
// p does not overflow. Fills `grad` (N x dim) when given.
double PNormResidual(const Eigen::MatrixXd& x, const Eigen::MatrixXd& target, double p,
                     Eigen::MatrixXd* grad) {
  const Eigen::Index n = x.rows();
  Eigen::MatrixXd r = Eigen::MatrixXd::Zero(n, n);
  Eigen::MatrixXd d = Distances(x);
  double worst = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) {
      r(i, j) = (d(i, j) - target(i, j)) / target(i, j);
      worst = std::max(worst, std::abs(r(i, j)));
    }
  }
  if (grad != nullptr) grad->setZero(n, x.cols());
  if (worst == 0.0) return 0.0;
  double sum = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) sum += std::pow(std::abs(r(i, j)) / worst, p);
  }
  const double f = worst * std::pow(sum, 1.0 / p);
  if (grad != nullptr) {
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = i + 1; j < n; ++j) {
        if (d(i, j) == 0.0) continue;
        const double dfdr = std::copysign(std::pow(std::abs(r(i, j)) / f, p - 1.0), r(i, j));
        const Eigen::RowVectorXd g = (dfdr / (d(i, j) * target(i, j))) * (x.row(i) - x.row(j));
        grad->row(i) += g;
        grad->row(j) -= g;
      }
    }
  }
  return f;
}

}  // namespace

Embedding EmbedProximities(const Eigen::MatrixXd& proximities, const EmbeddingParams& params) {
  const Eigen::Index n = proximities.rows();
  if (params.dimension != 2 && params.dimension != 3) {
    throw InvalidArgument("dimension", "expected 2 or 3, got " + std::to_string(params.dimension));
  }
  if (params.outer_iterations < 0) {
    throw InvalidArgument("outer_iterations",
                          "expected >= 0, got " + std::to_string(params.outer_iterations));
  }
  if (params.inner_iterations < 1) {
    throw InvalidArgument("inner_iterations",
                          "expected >= 1, got " + std::to_string(params.inner_iterations));
  }
  if (params.polish_iterations < 0) {
    throw InvalidArgument("polish_iterations",
                          "expected >= 0, got " + std::to_string(params.polish_iterations));
  }
  if (proximities.cols() != n) {
    throw InvalidArgument("proximities", "expected a square matrix, got " + std::to_string(n) + "x" +
                                             std::to_string(proximities.cols()));
  }
  if (n < 2) throw InvalidArgument("proximities", "expected at least 2 bases, got " + std::to_string(n));
  RequireFinite(proximities, "proximities");
  const double scale = proximities.cwiseAbs().maxCoeff();
  for (Eigen::Index i = 0; i < n; ++i) {
    if (proximities(i, i) != 0.0) {
      throw InvalidArgument("proximities", "expected a zero diagonal, element (" + std::to_string(i) + "," +
                                               std::to_string(i) + ") is " +
                                               std::to_string(proximities(i, i)));
    }
    for (Eigen::Index j = 0; j < n; ++j) {
      if (i == j) continue;
      if (!(proximities(i, j) > 0.0)) {
        throw InvalidArgument("proximities",
                              "expected off-diagonal values > 0 (Eq 4.2 divides by them), element (" +
                                  std::to_string(i) + "," + std::to_string(j) + ") is " +
                                  std::to_string(proximities(i, j)));
      }
      if (std::abs(proximities(i, j) - proximities(j, i)) > 1e-12 * scale) {
        throw InvalidArgument("proximities", "expected a symmetric matrix, elements (" + std::to_string(i) +
                                                 "," + std::to_string(j) + ") and (" + std::to_string(j) +
                                                 "," + std::to_string(i) + ") differ");
      }
    }
  }
  const Eigen::MatrixXd target = 0.5 * (proximities + proximities.transpose());
  const int dim = params.dimension;

  // Classical MDS: double-centred squared proximities, top `dim` eigenpairs.
  const Eigen::MatrixXd centering =
      Eigen::MatrixXd::Identity(n, n) - Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n));
  const Eigen::MatrixXd gram = -0.5 * centering * target.array().square().matrix() * centering;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(gram);
  Eigen::MatrixXd x = Eigen::MatrixXd::Zero(n, dim);
  for (int c = 0; c < dim && c < n; ++c) {
    const Eigen::Index src = n - 1 - c;
    x.col(c) = eig.eigenvectors().col(src) * std::sqrt(std::max(0.0, eig.eigenvalues()(src)));
  }
  Embedding out;
  Eigen::MatrixXd dist = Distances(x);
  out.initial_residual = MaxRelativeError(dist, target);
  out.points = x;
  out.residual = out.initial_residual;

  bool coincident = false;
  for (Eigen::Index i = 0; i < n && !coincident; ++i) {
    for (Eigen::Index j = i + 1; j < n; ++j) coincident = coincident || dist(i, j) <= 1e-12 * scale;
  }
  if (coincident) {
    std::mt19937_64 rng(params.seed);
    std::normal_distribution<double> normal(0.0, 1e-6 * scale);
    for (Eigen::Index i = 0; i < x.size(); ++i) x.data()[i] += normal(rng);
  }

  // Lawson-reweighted SMACOF. omega weights relative errors; the stress weights are omega / D².
  Eigen::MatrixXd omega = Eigen::MatrixXd::Ones(n, n);
  omega.diagonal().setZero();
  for (int round = 0; round < params.outer_iterations; ++round) {
    Eigen::MatrixXd w = omega.cwiseQuotient(target.array().square().matrix());
    w.diagonal().setZero();
    Eigen::MatrixXd v = -w;
    v.diagonal() = w.rowwise().sum();
    // V is singular along 1; V + 11ᵀ/N is not, and acts as V on the centred vectors the Guttman
    // transform produces (rows of B(X) sum to 0).
    const Eigen::LDLT<Eigen::MatrixXd> v_solver(
        v + Eigen::MatrixXd::Constant(n, n, 1.0 / static_cast<double>(n)));
    for (int it = 0; it < params.inner_iterations; ++it) {
      dist = Distances(x);
      Eigen::MatrixXd b = Eigen::MatrixXd::Zero(n, n);
      for (Eigen::Index i = 0; i < n; ++i) {
        for (Eigen::Index j = 0; j < n; ++j) {
          if (i != j && dist(i, j) > 0.0) b(i, j) = -w(i, j) * target(i, j) / dist(i, j);
        }
        b(i, i) = -b.row(i).sum();
      }
      x = v_solver.solve(b * x);
    }
    dist = Distances(x);
    const double residual = MaxRelativeError(dist, target);
    if (residual < out.residual) {
      out.residual = residual;
      out.points = x;
    }
    if (residual == 0.0) break;
    // Lawson's rule; the floor keeps a pair whose error vanished from dropping out for good.
    double total = 0.0;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (i == j) continue;
        omega(i, j) *= std::abs(dist(i, j) - target(i, j)) / target(i, j);
        total += omega(i, j);
      }
    }
    if (!(total > 0.0)) break;
    const double floor = 1e-12;
    for (Eigen::Index i = 0; i < n; ++i) {
      for (Eigen::Index j = 0; j < n; ++j) {
        if (i != j) omega(i, j) = std::max(omega(i, j) * static_cast<double>(n * (n - 1)) / total, floor);
      }
    }
  }

  // Polish: gradient descent with Armijo backtracking on F_p for doubling p, from the best
  // iterate. F_p >= max |r|, and the true maximum of every accepted step is tracked.
  x = out.points;
  for (double p = 4.0; p <= 512.0 && out.residual > 0.0; p *= 2.0) {
    Eigen::MatrixXd grad;
    double f = PNormResidual(x, target, p, &grad);
    double step = 1e-3 * scale * scale;
    for (int it = 0; it < params.polish_iterations; ++it) {
      const double g2 = grad.squaredNorm();
      if (!(g2 > 0.0)) break;
      bool accepted = false;
      for (int halving = 0; halving < 60; ++halving) {
        const Eigen::MatrixXd trial = x - step * grad;
        const double ft = PNormResidual(trial, target, p, nullptr);
        if (ft <= f - 1e-4 * step * g2) {
          x = trial;
          accepted = true;
          break;
        }
        step *= 0.5;
      }
      if (!accepted) break;
      f = PNormResidual(x, target, p, &grad);
      step *= 2.0;
      const double residual = MaxRelativeError(Distances(x), target);
      if (residual < out.residual) {
        out.residual = residual;
        out.points = x;
      }
    }
    x = out.points;
  }
  out.points.rowwise() -= out.points.colwise().mean();
  return out;
}

}  // namespace synergos::synergy
