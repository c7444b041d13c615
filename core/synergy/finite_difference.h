#pragma once
// Velocities of a recorded motion by m-order accurate finite differences (thesis Section 3.1.2,
// Eq 3.1), the input of first-order synergy bases.

#include <Eigen/Core>
#include <vector>

namespace synergos::synergy {

/// Weights w_i such that f'(x0) ~ sum_i w_i f(nodes[i]) (or the `derivative`-th derivative), exact
/// for polynomials of degree < nodes.size() (Fornberg 1988, "Generation of finite difference
/// formulas on arbitrarily spaced grids"). @throws InvalidArgument (field "nodes") if there are
/// not more nodes than `derivative` or two nodes coincide.
std::vector<double> FornbergWeights(int derivative, double x0, const std::vector<double>& nodes);

struct FiniteDifferenceParams {
  /// m of Eq 3.1: accuracy order, even, >= 2 (the thesis uses 2). Each velocity uses m + 1 samples,
  /// so a recording needs more than m samples. Default 2.
  int order = 2;
  /// Time stamps are uniform when (max step - min step) / mean step <= this; otherwise the
  /// recording is first resampled at the mean rate by linear interpolation. Dimensionless, >= 0.
  /// Default 1e-3 (a 0.1 % jitter changes a velocity by about as much).
  double uniform_tolerance = 1e-3;
  /// Empty, or one flag per coordinate: true for continuous (unlimited revolute) joints, whose
  /// consecutive differences are wrapped to [-π, π) (the recording is unwrapped before
  /// interpolation and differencing). Default empty: no coordinate wrapped.
  std::vector<bool> continuous;
};

struct VelocityEstimate {
  Eigen::MatrixXd velocities;      ///< M x n, row k is the velocity at times(k), units per second
  Eigen::MatrixXd configurations;  ///< M x n configurations the velocities belong to (resampled,
                                   ///< continuous coordinates unwrapped)
  Eigen::VectorXd times;           ///< M uniform time stamps (s) of the rows above
  bool resampled = false;          ///< the input time stamps were not uniform and were resampled
  double rate = 0.0;               ///< samples per second of the uniform grid used
};

/// Eq 3.1: forward differences for the first m/2 samples, central inside, backward for the last
/// m/2, each of accuracy m, with Fornberg weights. `times` (M, strictly increasing, seconds) and
/// `configurations` (M x n, one sample per row).
/// @throws InvalidArgument naming "times", "configurations", "order", "uniform_tolerance" or
/// "continuous" on malformed input (sizes, NaN, non-increasing times, M <= m, odd m).
VelocityEstimate EstimateVelocities(const Eigen::VectorXd& times, const Eigen::MatrixXd& configurations,
                                    const FiniteDifferenceParams& params = {});

}  // namespace synergos::synergy
