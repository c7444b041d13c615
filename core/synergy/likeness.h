#pragma once
// Task likeness (thesis Section 3.2.1, Eq 3.14-3.17) and proximity (Eq 4.1).

#include "core/synergy/basis.h"

namespace synergos::synergy {

struct LikenessParams {
  /// Both covariances are replaced by Σ + εI with ε = regularisation · (tr Σ_A + tr Σ_B) / (2n)
  /// (and σ_j² by σ_j² + ε), so that singular covariances (fewer samples than coordinates, a
  /// locked joint) give a finite, symmetric L with L(A, A) = 1. Dimensionless, >= 0; default 1e-6
  /// (rounding in forming Σ_A + Σ_B perturbs its eigenvalues by ~1e-16 tr, so a smaller ε makes
  /// log-determinants of singular covariances inaccurate: 1e-9 gives L(A, A) = 1 only to ~1e-6).
  /// When both traces are 0, ε = regularisation (in squared coordinate units).
  double regularisation = 1e-6;
};

/// L(A, B) in (0, 1], Eq 3.14-3.17: the Bhattacharyya-type overlap of the two Gaussians. Mean
/// differences of angular coordinates are wrapped to [-π, π). Computed with log-determinants;
/// near-singular covariances are regularised (docs/synergy-deviations.md).
/// Uses mean, covariance and sigma of each basis (sigma must be the square roots of the
/// covariance's eigenvalues, sorted decreasing, as ComputeBasis makes them).
/// @throws InvalidArgument if the bases have different dimensions or kinds.
double TaskLikeness(const SynergyBasis& a, const SynergyBasis& b);
double TaskLikeness(const SynergyBasis& a, const SynergyBasis& b, const LikenessParams& params);

/// log L(A, B) <= 0, finite where L itself would underflow to 0 (far-apart bases).
double LogTaskLikeness(const SynergyBasis& a, const SynergyBasis& b, const LikenessParams& params = {});

/// D = 1 - L (Eq 4.1).
inline double Proximity(const SynergyBasis& a, const SynergyBasis& b) {
  return 1.0 - TaskLikeness(a, b);
}

}  // namespace synergos::synergy
