#pragma once
// FOS-BKPIECE and FOS-KPIECE: KPIECE-like planners whose trees follow the synergy-tree vector field
// (thesis Section 4.4.2). OMPL-facing header (see ompl_bridge.h).

#include <ompl/base/Planner.h>
#include <ompl/util/RandomNumbers.h>

#include <Eigen/Core>
#include <cstdint>
#include <memory>

#include "core/planning/bidirectional_trees.h"
#include "core/planning/first_order.h"
#include "core/synergy/vector_field.h"

namespace synergos::planning {

/// First-Order-Synergies (Bidirectional) KPIECE, thesis Section 4.4.2, Algorithms 9 (FOS-BKPIECE)
/// and 10 (EXTEND); after Şucan and Kavraki's KPIECE (2012). Planning is in the whole space; B_k (k
/// from the 95 % rule of the zero-order basis: the frame of the synergy tree or box given) only
/// measures coverage: each tree G is projected onto B_k's coordinates and discretised into tree cells,
/// `cells_per_axis` (20) along each axis (BoxProjection). Cells are exterior (some neighbour cell
/// empty) or interior and ranked by KPIECE's importance score(1 + log iteration)/(1 + d) /
/// ((neighbours + 1) coverage selections), d the ADDSEGMENT closeness estimate.
///
/// One iteration (Alg 9): q_init uniform from the cell SELECTCELL gives (exterior with probability
/// max(border_fraction, exterior fraction), KPIECE's rule); q_bias uniform from the other grid's top
/// exterior cell; EXTEND (Alg 10): q_new = q_bias when |q_bias - q_init| <= ε, otherwise
/// q_init + ε v̂_new with v̂_new the Eq 4.11 blend (BlendDirection, the tree's adaptive λ of Eq 4.12,
/// scaled by |f| / mean |f|) of v̂_field = f(q_init)/|f| (reversed in the tree rooted at the goal,
/// lines 5-6) and v̂_rand, which with probability P_bias (0.05) points at q_bias and otherwise is a
/// random unit vector with v̂_rand·(q_init - q_parent) >= 0 (lines 7-11); the segment is added when
/// collision-free with d = |q_bias - q_new|, otherwise the cell's score is multiplied by
/// `failed_expansion_score_factor` (KPIECE's rule; not in Alg 10). Then q_bridge uniform from the other
/// grid's cell containing q_new's projection; a collision-free q_new -> q_bridge connects the trees
/// (lines 8-11). The trees swap roles (line 12).
///
/// FOS-KPIECE (`bidirectional = false`, the thesis's non-bidirectional version): the same loop with
/// the other grid holding only q_goal and never grown nor swapped in, so q_bias is the goal and the
/// tree connects when q_new projects into the goal's cell.
///
/// δ of Eq 4.12 is the distance from q_new to the closest of q_init and the (at most 64 latest)
/// configurations of q_new's tree cell: KPIECE keeps no nearest-neighbour structure. The field
/// and the steps use group order (StateValues). Random numbers: the space's sampler (seeded per
/// instance by SeedSamplers) and the planner's RNG, seeded by "seed" or, when 0, from the sampler.
///
/// Parameters (declareParam): "range" ε (0 = 0.05 x maximum extent), "p_bias" (0.05),
/// "cells_per_axis" (20), "border_fraction" (0.9), "failed_expansion_score_factor" (0.5),
/// "lambda_min", "lambda_max", "max_iterations" (0 = none, per solve()), "seed".
///
/// solve() resumes: a later call continues the same trees, grids, λs, tree to grow next and
/// generators where the previous call stopped (the time-sliced race), so solves of n1 and n2
/// iterations grow the trees of one solve of n1 + n2 iterations. clear() starts over.
class FosKpiece : public ompl::base::Planner, public PlannerCounters {
 public:
  /// `field`: f of Algorithm 10 line 4 (the synergy tree); `frame`: B_k of the tree cells.
  FosKpiece(const ompl::base::SpaceInformationPtr& si, std::shared_ptr<const synergy::VectorField> field,
            TreeCellFrame frame, bool bidirectional);
  ~FosKpiece() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setRange(double v) { range_ = v; }
  double getRange() const { return range_; }
  void setPBias(double v) { p_bias_ = v; }
  double getPBias() const { return p_bias_; }
  void setCellsPerAxis(unsigned int v) { cells_per_axis_ = v; }
  unsigned int getCellsPerAxis() const { return cells_per_axis_; }
  void setBorderFraction(double v) { border_fraction_ = v; }
  double getBorderFraction() const { return border_fraction_; }
  void setFailedExpansionScoreFactor(double v) { failed_factor_ = v; }
  double getFailedExpansionScoreFactor() const { return failed_factor_; }
  void setLambdaMin(double v) { lambda_min_ = v; }
  double getLambdaMin() const { return lambda_min_; }
  void setLambdaMax(double v) { lambda_max_ = v; }
  double getLambdaMax() const { return lambda_max_; }
  void setMaxIterations(unsigned int n) { max_iterations_ = n; }
  unsigned int getMaxIterations() const { return max_iterations_; }
  void setSeed(unsigned int s) { seed_ = s; }
  unsigned int getSeed() const { return seed_; }

  bool bidirectional() const { return bidirectional_; }
  /// Iterations of the last solve().
  std::uint64_t iterations() const override { return iterations_; }
  std::size_t tree_nodes() const override;
  std::size_t tree_cells() const;
  std::uint64_t motions_checked() const { return motions_checked_; }
  std::uint64_t motions_valid() const { return motions_valid_; }

 private:
  struct Motion;
  struct TreeGrid;
  Motion* Extend(TreeGrid& g, Motion* init, const Motion* bias);
  void AddMotion(TreeGrid& g, Motion* m, double d);
  Motion* RandomMotionIn(const TreeGrid& g, const Eigen::VectorXi& coord);

  std::shared_ptr<const synergy::VectorField> field_;
  TreeCellFrame frame_;
  bool bidirectional_;
  std::unique_ptr<StateValues> values_;
  std::shared_ptr<BoxProjection> projection_;
  std::unique_ptr<TreeGrid> start_, goal_;
  ompl::base::StateSamplerPtr sampler_;
  ompl::RNG rng_;
  double range_ = 0.0, step_ = 0.0, p_bias_ = 0.05, border_fraction_ = 0.9, failed_factor_ = 0.5;
  double lambda_min_ = kLambdaMin, lambda_max_ = kLambdaMax, mean_norm_ = 1.0;
  unsigned int cells_per_axis_ = 20, max_iterations_ = 0, seed_ = 0;
  std::uint64_t iterations_ = 0, motions_checked_ = 0, motions_valid_ = 0;
  std::pair<const Motion*, const Motion*> connection_{nullptr, nullptr};
  bool grow_goal_tree_ = false;  // the tree the next iteration grows (line 12 swaps them)
};

}  // namespace synergos::planning
