#pragma once
// Phase detection of grasping demonstrations (thesis Section 5.2.2): the transition time t between
// the pre-grasp and the grasp phase is the one minimising L(Q_t-, Q_t+), the task likeness of the
// configurations recorded before and after t.

#include <Eigen/Core>
#include <string>
#include <vector>

#include "core/synergy/basis.h"

namespace synergos::synergy {

struct PhaseDetectionParams {
  /// Minimum samples in each phase; splits leaving fewer on either side are not considered. At
  /// least 2 (a covariance needs two samples); with n coordinates, n + 1 or more keeps both
  /// covariances full-rank. Default 10.
  int min_samples_per_phase = 10;
};

/// Result of phase detection for one demonstration.
struct PhaseSplit {
  std::string recording;       ///< name of the demonstration (set by the caller; empty here)
  int split_index = 0;         ///< first sample of the grasp phase; rows before it are pre-grasp
  double transition_time = 0;  ///< s: midpoint of times[split_index - 1] and times[split_index]
  double likeness = 1.0;       ///< L(Q_t-, Q_t+) at the split, in (0, 1]
  int num_samples = 0;         ///< M, samples in the demonstration
};

/// Section 5.2.2: evaluates every split index s in [min, M - min] (Q_t- = rows [0, s), Q_t+ = rows
/// [s, M)) and returns the one of least likeness (ties: the earliest). `times`: M strictly
/// increasing time stamps, s; `configurations`: M x n, one sample per row, in time order; `kinds`:
/// n entries (angular mean differences are wrapped in the likeness).
/// @throws InvalidArgument naming "times", "configurations", "kinds" or "params" (sizes, NaN,
/// non-increasing times, fewer than 2 * min_samples_per_phase samples).
PhaseSplit DetectPhaseTransition(const Eigen::VectorXd& times, const Eigen::MatrixXd& configurations,
                                 const std::vector<CoordinateKind>& kinds,
                                 const PhaseDetectionParams& params = {});

}  // namespace synergos::synergy
