#pragma once
// Human-likeness index H of a path against a field of first-order synergy bases (thesis Section
// 3.2.2, Eq 3.28-3.34, Algorithm 1 MISALIGNMENT).

#include <Eigen/Core>
#include <vector>

#include "core/synergy/basis.h"

namespace synergos::synergy {

/// FoSBasis(q) of Algorithm 1: the first-order basis assigned to configuration q, or nullptr where
/// none is available. Implementations must be safe to call concurrently if H is computed from
/// several threads; the returned basis must outlive the call that uses it.
class FirstOrderField {
 public:
  virtual ~FirstOrderField() = default;
  virtual const SynergyBasis* BasisAt(const Eigen::VectorXd& q) const = 0;
};

struct HumanLikenessParams {
  /// Σ^-1 of Eq 3.30 is taken as (Σ + εI)^-1 with ε = regularisation · tr Σ / n, so that bases
  /// from fewer samples than coordinates stay usable. Dimensionless, >= 0; default 1e-9.
  double regularisation = 1e-9;
  /// Empty, or one flag per coordinate: true for continuous joints, whose segment differences
  /// q_{i+1} - q_i are wrapped to [-π, π) (the rectilinear motion takes the short way round).
  /// Default empty.
  std::vector<bool> continuous;
};

/// η of Eq 3.29 for advance direction v (velocity space of `basis`): 1 when basis is nullptr
/// (Algorithm 1, line 2), otherwise acos((1 - ρ) Φ_μ + ρ Φ_Σ) / π in [0, 1], with Φ_μ (Eq 3.30),
/// Φ_Σ (Eq 3.31) and ρ (Eq 3.33). Degenerate cases, each the limit of the formula:
/// v·μ = 0 or μ = 0 gives Φ_μ = 0; μ = 0 gives ρ = 1; μᵀΣμ = 0 with μ ≠ 0 gives ρ = 0;
/// σ_1 = 0 gives Φ_Σ = 0.
/// @throws InvalidArgument (field "v") on a zero, non-finite or wrongly sized v, (field "basis")
/// on inconsistent basis sizes.
double Misalignment(const SynergyBasis* basis, const Eigen::VectorXd& v,
                    const HumanLikenessParams& params = {});

/// Algorithm 1: Misalignment(field.BasisAt(q), v).
double Misalignment(const FirstOrderField& field, const Eigen::VectorXd& q, const Eigen::VectorXd& v,
                    const HumanLikenessParams& params = {});

/// Eq 3.34: H ≈ 1 - Σ_i η(q_i, q_{i+1} - q_i) |q_{i+1} - q_i| / L over the rectilinear segments of
/// `path` (L = total length; zero-length segments carry no weight). H ∈ [0, 1]; 0 when no
/// configuration of the path has a basis (η = 1 everywhere).
/// @throws InvalidArgument (field "path") with fewer than 2 configurations, differing sizes, NaN,
/// or zero total length; (field "continuous") on a flag count other than 0 or n.
double HumanLikeness(const FirstOrderField& field, const std::vector<Eigen::VectorXd>& path,
                     const HumanLikenessParams& params = {});

}  // namespace synergos::synergy
