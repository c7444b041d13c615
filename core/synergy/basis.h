#pragma once
// Synergy bases (thesis Section 3.1.1 zero-order, 3.1.2 first-order): the principal components of a
// set of configuration (or velocity) samples.

#include <Eigen/Core>
#include <string>
#include <vector>

namespace synergos::synergy {

/// Per-coordinate behaviour relevant to statistics: revolute coordinates have their mean
/// differences wrapped to [-π, π) in the task likeness (Eq 3.14-3.17), prismatic ones do not.
enum class CoordinateKind { kLinear, kAngular };

/// A synergy basis of n coordinates (Section 3.1.1): barycenter μ, covariance Σ, and its
/// eigen-decomposition sorted by decreasing variance.
struct SynergyBasis {
  Eigen::VectorXd mean;        ///< μ, n
  Eigen::MatrixXd covariance;  ///< Σ, n x n (sample covariance, divided by N-1)
  /// U: column i is the i-th synergy (unit eigenvector), sorted by decreasing variance. Sign rule:
  /// the component of largest magnitude of each column is positive (ties: the lowest index).
  Eigen::MatrixXd axes;
  Eigen::VectorXd sigma;              ///< standard deviations σ_i = sqrt(eigenvalue_i), decreasing, >= 0
  int num_samples = 0;                ///< N
  std::vector<CoordinateKind> kinds;  ///< n entries

  int dimension() const { return static_cast<int>(mean.size()); }
};

/// Basis of `samples` (one sample per row, n columns). Requires at least 2 rows and finite values.
/// @throws InvalidArgument (field "samples") otherwise, and when kinds.size() != n.
SynergyBasis ComputeBasis(const Eigen::MatrixXd& samples, const std::vector<CoordinateKind>& kinds);

/// First-order basis (Section 3.1.2) of velocity samples (one per row, e.g. from
/// EstimateVelocities in finite_difference.h). Velocities are never wrapped, so every coordinate is
/// kLinear. @throws InvalidArgument (field "velocities") as ComputeBasis.
SynergyBasis ComputeFirstOrderBasis(const Eigen::MatrixXd& velocities);

/// The basis of a known mean and covariance: the eigen-decomposition sorted by decreasing variance,
/// with the sign rule above. `with_axes = false` leaves `axes` empty (σ, μ and Σ are all that the
/// task likeness reads, and eigenvalues alone are several times cheaper).
/// @throws InvalidArgument naming `field` if the decomposition does not converge.
SynergyBasis BasisFromCovariance(Eigen::VectorXd mean, Eigen::MatrixXd covariance, int num_samples,
                                 const std::vector<CoordinateKind>& kinds, bool with_axes = true,
                                 const std::string& field = "samples");

/// The basis that ComputeBasis would give for `count` samples whose values minus `shift` have sum
/// `sum` (n) and sum of outer products `outer` (n x n, lower triangle read), up to rounding. Lets
/// the synergy tree, sector tree and phase detection evaluate many splits from running sums.
SynergyBasis BasisFromMoments(const Eigen::VectorXd& shift, int count, const Eigen::VectorXd& sum,
                              const Eigen::MatrixXd& outer, const std::vector<CoordinateKind>& kinds,
                              bool with_axes = true);

}  // namespace synergos::synergy
