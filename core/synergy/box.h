#pragma once
// The synergy box B and its reduced form B_k (thesis Section 3.1.3, Eq 3.2 and Eq 3.6-3.8).

#include <Eigen/Core>
#include <random>

#include "core/synergy/basis.h"

namespace synergos::synergy {

/// erf^-1(y) for y in (-1, 1), to a few ulps: Giles' single-precision approximation ("Approximating
/// the erfinv function", GPU Computing Gems, 2011) refined by Newton steps on std::erf, and on
/// log std::erfc for |y| >= 0.5 (no cancellation in erf(x) - y; well scaled far in the tail).
/// ±infinity at ±1.
/// @throws InvalidArgument (field "y") if y is NaN or outside [-1, 1].
double InverseErf(double y);

/// λ of Eq 3.2, λ = √2 erf^-1((1 - α)^(1/n)): the n-dimensional box with half-widths λσ_j holds the
/// fraction 1 - α of N(μ, Σ) (the proof, Eq 3.8: each axis holds (1 - α)^(1/n), the product 1 - α).
/// @throws InvalidArgument (field "alpha") unless 0 < α < 1, (field "n") unless n >= 1.
double BoxLambda(double alpha, int n);

struct SynergyBoxParams {
  /// α of Eq 3.2 as a fraction in (0, 1): B (all n synergies) holds 1 - α of the Gaussian of the
  /// samples. Default 0.05 (the thesis gives no value).
  double alpha = 0.05;
  /// β of Section 3.1.3 as a fraction in [0, 1): B_k keeps the smallest k whose accumulated variance
  /// σ_1² + ... + σ_k² reaches (1 - β) of the total. Default 0.05 (the thesis's 95 %, Section 4.2.1).
  double beta = 0.05;
};

/// B_k: the k-dimensional box μ + U_k z, z ∈ [-λσ_1, λσ_1] x ... x [-λσ_k, λσ_k], lying in the
/// configuration space of the basis (n coordinates). λ is that of the full box B (Eq 3.2 with n),
/// so B_k is a face-parallel slice of B through μ, as in the thesis. k = n when β = 0 (unless
/// trailing variances are exactly 0); k = 0 (the single point μ) when the total variance is 0.
/// Coordinates are used as given (no wrapping): build the basis on angle-adjusted samples
/// (angle_adjust.h).
class SynergyBox {
 public:
  /// @throws InvalidArgument naming "alpha", "beta" or "basis" (inconsistent or non-finite sizes).
  explicit SynergyBox(const SynergyBasis& basis, const SynergyBoxParams& params = {});

  int dimension() const { return static_cast<int>(half_widths_.size()); }   ///< k
  int ambient_dimension() const { return static_cast<int>(mean_.size()); }  ///< n
  double lambda() const { return lambda_; }
  const Eigen::VectorXd& mean() const { return mean_; }                ///< μ, n
  const Eigen::MatrixXd& axes() const { return axes_; }                ///< U_k, n x k
  const Eigen::VectorXd& half_widths() const { return half_widths_; }  ///< λσ_j, k

  /// q = μ + U_k z. @throws InvalidArgument (field "z") on a size other than k or NaN.
  Eigen::VectorXd ToConfiguration(const Eigen::VectorXd& z) const;
  /// z = U_kᵀ (q - μ), the coordinates of the orthogonal projection of q onto the box's flat.
  /// @throws InvalidArgument (field "q") on a size other than n or NaN.
  Eigen::VectorXd ToBoxCoordinates(const Eigen::VectorXd& q) const;
  /// Closest point of B_k to q (Euclidean). Because U_k has orthonormal columns,
  /// |μ + U_k z - q|² = |z - U_kᵀ(q - μ)|² + |(I - U_k U_kᵀ)(q - μ)|², so the minimiser over the box is
  /// the per-axis clamp of z = U_kᵀ(q - μ). @throws as ToBoxCoordinates.
  Eigen::VectorXd Project(const Eigen::VectorXd& q) const;
  /// True when U_kᵀ(q - μ) lies in the box (q's projection onto the flat is inside; the
  /// distance of q from the flat is not tested). For k = n this is q ∈ B.
  /// `tolerance` (configuration units) widens each half-width, so that Project(q) is contained
  /// despite rounding.
  bool ContainsProjection(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  /// True when q ∈ B_k up to `tolerance` (configuration units): the projection is inside the box
  /// widened by `tolerance` and q is at most `tolerance` from the flat.
  bool Contains(const Eigen::VectorXd& q, double tolerance = 1e-9) const;
  /// Uniform sample of z in the box (k values), from 53-bit draws of `rng` (reproducible across
  /// standard libraries, unlike std::uniform_real_distribution).
  Eigen::VectorXd SampleCoordinates(std::mt19937_64& rng) const;
  /// ToConfiguration(SampleCoordinates(rng)).
  Eigen::VectorXd Sample(std::mt19937_64& rng) const;

 private:
  Eigen::VectorXd mean_;
  Eigen::MatrixXd axes_;
  Eigen::VectorXd half_widths_;
  double lambda_ = 0.0;
};

/// Smallest k with σ_1² + ... + σ_k² >= (1 - β) Σ σ_j² (Section 3.1.3); 0 when the total is 0.
/// @throws InvalidArgument (field "beta") unless 0 <= β < 1, (field "sigma") on NaN or negatives.
int ReducedDimension(const Eigen::VectorXd& sigma, double beta);

}  // namespace synergos::synergy
