#pragma once
// Adjustment of joints whose range is wider than 2π before a PCA (thesis Section 3.1.4,
// Eq 3.12-3.13): each sample of such a joint is shifted by ±2π, when needed, so that the samples
// group around their circular mean with minimal variance.

#include <Eigen/Core>

namespace synergos::synergy {

struct AngleAdjustment {
  /// Per coordinate: true when the joint's range (upper - lower) exceeds 2π and it was processed.
  Eigen::Array<bool, Eigen::Dynamic, 1> processed;
  /// θ̄_j of Eq 3.12, relative to the range centre (lower + upper) / 2, in [-π, π); 0 for
  /// unprocessed coordinates and when R_j is (numerically) 0.
  Eigen::VectorXd mean_angle;
  /// R_j = sqrt(S̄_j² + C̄_j²) of Eq 3.12, in [0, 1]; 0 for unprocessed coordinates.
  Eigen::VectorXd resultant_length;
  int num_shifted = 0;             ///< sample values changed by Eq 3.13
  int num_kept_out_of_limits = 0;  ///< values Eq 3.13 would have pushed outside [lower, upper], kept as given
};

/// R_j below this is treated as 0 (uniformly spread angles, θ̄_j = 0 as the thesis chooses).
constexpr double kUndefinedMeanResultant = 1e-12;

/// Eq 3.12-3.13 on the columns j of `samples` (one sample per row) with upper(j) - lower(j) > 2π,
/// in place. The thesis assumes ranges centred at 0; a range centred at c is handled on θ - c.
/// Values with |θ - c| <= 2π follow Eq 3.13 literally (θ - sign(θ) 2π when |θ - θ̄| > π); values
/// farther out (ranges wider than 4π or unlimited joints, lower/upper = ∓infinity, centre 0) are
/// moved to θ̄ + WrapToPi(θ - θ̄), which coincides with Eq 3.13 on [-2π, 2π]. A shift that would
/// leave [lower, upper] is not applied (counted in num_kept_out_of_limits).
/// @throws InvalidArgument naming "samples" (NaN, no rows), "lower" or "upper" (sizes, NaN,
/// lower > upper).
AngleAdjustment AdjustWideRangeAngles(Eigen::MatrixXd& samples, const Eigen::VectorXd& lower,
                                      const Eigen::VectorXd& upper);

}  // namespace synergos::synergy
