#include "core/synergy/phase.h"

#include <string>

#include "core/common/check.h"
#include "core/common/error.h"
#include "core/synergy/likeness.h"
#include "core/synergy/synergy_tree.h"

namespace synergos::synergy {

PhaseSplit DetectPhaseTransition(const Eigen::VectorXd& times, const Eigen::MatrixXd& configurations,
                                 const std::vector<CoordinateKind>& kinds,
                                 const PhaseDetectionParams& params) {
  const int min = params.min_samples_per_phase;
  if (min < 2)
    throw InvalidArgument("params.min_samples_per_phase", "expected >= 2, got " + std::to_string(min));
  const Eigen::Index count = configurations.rows();
  const Eigen::Index n = configurations.cols();
  RequireSize(times.size(), count, "times");
  RequireSize(static_cast<Eigen::Index>(kinds.size()), n, "kinds");
  if (n < 1) throw InvalidArgument("configurations", "expected at least 1 column, got 0");
  if (count < 2 * min) {
    throw InvalidArgument("configurations",
                          "expected at least 2 x min_samples_per_phase = " + std::to_string(2 * min) +
                              " samples, got " + std::to_string(count));
  }
  RequireFinite(times, "times");
  RequireFinite(configurations, "configurations");
  for (Eigen::Index i = 1; i < count; ++i) {
    if (!(times(i) > times(i - 1))) {
      throw InvalidArgument("times", "expected strictly increasing time stamps; times[" + std::to_string(i) +
                                         "] = " + std::to_string(times(i)) + " after " +
                                         std::to_string(times(i - 1)));
    }
  }

  // Running moments about the overall mean: each candidate costs two n x n eigenvalue problems.
  const Eigen::VectorXd shift = configurations.colwise().mean().transpose();
  const Eigen::MatrixXd centered = configurations.rowwise() - shift.transpose();
  const Eigen::VectorXd total_sum = centered.colwise().sum().transpose();
  Eigen::MatrixXd total_outer = Eigen::MatrixXd::Zero(n, n);
  total_outer.selfadjointView<Eigen::Lower>().rankUpdate(centered.transpose());

  Eigen::VectorXd left_sum = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd left_outer = Eigen::MatrixXd::Zero(n, n);
  PhaseSplit best;
  best.num_samples = static_cast<int>(count);
  best.likeness = 2.0;  // above any likeness: the first candidate wins
  for (Eigen::Index s = 1; s <= count - min; ++s) {
    const Eigen::VectorXd row = centered.row(s - 1).transpose();
    left_sum += row;
    left_outer.selfadjointView<Eigen::Lower>().rankUpdate(row);
    if (s < min) continue;
    const SynergyBasis before =
        BasisFromMoments(shift, static_cast<int>(s), left_sum, left_outer, kinds);
    const SynergyBasis after = BasisFromMoments(
        shift, static_cast<int>(count - s), total_sum - left_sum, total_outer - left_outer, kinds);
    const double l = TaskLikeness(before, after);  // L(Q_t-, Q_t+), Section 5.2.2
    if (l < best.likeness) {
      best.likeness = l;
      best.split_index = static_cast<int>(s);
    }
  }
  best.transition_time = 0.5 * (times(best.split_index - 1) + times(best.split_index));
  return best;
}

}  // namespace synergos::synergy
