#pragma once
// Euclidean picture of task proximities (thesis Section 4.2.3, Eq 4.1-4.2): points in 2-D or 3-D
// whose distances d_ij approximate D_ij = 1 - L_ij with minimal maximum relative error.

#include <Eigen/Core>
#include <cstdint>

namespace synergos::synergy {

struct EmbeddingParams {
  int dimension = 2;           ///< 2 or 3. Default 2 (Fig 4.4).
  int outer_iterations = 200;  ///< Lawson reweighting rounds, >= 0. Default 200.
  int inner_iterations = 30;   ///< SMACOF (Guttman transform) steps per round, >= 1. Default 30.
  /// Gradient steps per stage of the final p-norm polish (p = 4, 8, ..., 512), >= 0. Default 300.
  int polish_iterations = 300;
  /// Seeds the tiny perturbation applied only when the classical-MDS start has coincident points
  /// (the Guttman transform cannot separate them). Default 1.
  std::uint64_t seed = 1;
};

struct Embedding {
  Eigen::MatrixXd points;         ///< N x dimension; centred at the origin, axes arbitrary
  double residual = 0.0;          ///< max_{i<j} |d_ij - D_ij| / D_ij of `points` (Eq 4.2 with |.|)
  double initial_residual = 0.0;  ///< the same for the classical-MDS start
};

/// Minimises Eq 4.2 (with the absolute value the thesis's "maximum relative error" means) by
/// classical multidimensional scaling followed by a minimax refinement: weighted stress
/// majorisation (SMACOF) whose relative-error weights are updated by Lawson's rule
/// w_ij <- w_ij |r_ij| / Σ w |r|, then a polish by gradient descent on the p-norm of the relative
/// errors for p doubling from 4 to 512 (a smooth stand-in for the maximum, which is not
/// differentiable), keeping the best iterate throughout. Deterministic for a given seed. A local
/// method: the residual is what was reached, not a certified optimum; it never exceeds
/// initial_residual.
/// @throws InvalidArgument naming "proximities" (not square, N < 2, NaN, not symmetric, nonzero
/// diagonal, off-diagonal <= 0) or "dimension" / "outer_iterations" / "inner_iterations" /
/// "polish_iterations".
Embedding EmbedProximities(const Eigen::MatrixXd& proximities, const EmbeddingParams& params = {});

}  // namespace synergos::synergy
