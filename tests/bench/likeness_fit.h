#pragma once
// The arithmetic of thesis Section 4.2.3's likeness experiments (docs/experiments.md, "Table 4.4 and
// Fig 4.5"): the normalised planning time t̂ (Eq 4.3), the least-squares plane t̂ = κ0 + κ_L L + κ_k k
// of Fig 4.5, and the dense samples of a solution path that the virtual synergies of Table 4.4 are
// computed from.

#include <Eigen/Core>
#include <vector>

namespace synergos::bench {

/// Eq 4.3: t̂_i = (t_i − t_min) / (t_max − t_min), t_min and t_max over the finite entries of
/// `times` (the mean times of one task solved with each synergy set, and without synergies). Entries
/// that are not finite (a cell without a solved run) stay NaN and take no part in t_min, t_max;
/// every entry is NaN when fewer than two finite times exist or all of them are equal.
std::vector<double> NormalisedTimes(const std::vector<double>& times);

/// The plane t̂ = κ0 + κ_L L + κ_k k fitted by least squares to the points (L_i, k_i, t̂_i) (Fig 4.5).
struct PlaneFit {
  int points = 0;           ///< points used (the finite ones)
  bool determined = false;  ///< at least 3 points whose (1, L, k) rows have rank 3
  double k0 = 0.0, k_likeness = 0.0, k_dimension = 0.0;  ///< κ0, κ_L, κ_k (0 when not determined)
  double rms_residual = 0.0;                             ///< of t̂ at the points
};

/// Fits the plane to the points whose three values are all finite. Equal-length inputs.
/// @throws InvalidArgument (field "likeness") for different lengths.
PlaneFit FitTimePlane(const std::vector<double>& likeness, const std::vector<double>& dimension,
                      const std::vector<double>& t_hat);

/// The configurations of `path` (group order) every `max_step` rad at most: each segment q_s → q_s+1
/// split into ceil(max_j |Δq_j| / max_step) equal steps, its start kept, the last configuration
/// added once (a constant-speed execution of the path sampled at a fixed rate). Coordinates with
/// `continuous[j]` move the shorter way round (Δ wrapped to [−π, π)). `continuous` empty: none.
/// @throws InvalidArgument (field "max_step") unless max_step > 0; (field "continuous") for a
/// `continuous` of the wrong size.
std::vector<Eigen::VectorXd> DensifyPath(const std::vector<Eigen::VectorXd>& path, double max_step,
                                         const std::vector<bool>& continuous = {});

}  // namespace synergos::bench
