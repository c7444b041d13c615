#pragma once
// ZOS-RRTConnect: RRT-Connect in the zero-order synergy box B_k. OMPL-facing header (see
// ompl_bridge.h): included by synergos::planning's sources and by code that drives OMPL itself.

#include <ompl/base/Planner.h>

#include <cstdint>
#include <memory>

#include "core/planning/bidirectional_trees.h"

namespace synergos::planning {

/// Zero-order-synergy RRT-Connect, thesis Section 4.2.2 (Algorithms 2-4; Kuffner and LaValle,
/// 2000): two trees T_A (rooted at q'_start) and T_B (rooted at q'_goal); each iteration samples
/// q_rand (Alg 2 line 4), EXTENDs T_A one step of at most ε towards it (Alg 3) and, when that
/// succeeded, CONNECTs T_B to the new configuration by repeated EXTEND (Alg 4); the trees swap
/// roles after every iteration (Alg 2 line 8).
///
/// "Planning in B_k" is a property of the space: run it on a SpaceInformation over BkStateSpace
/// (ompl_bridge.h), whose sampler draws q_rand uniformly in the box and whose validity checker maps
/// z to q = μ + U_k z; the start and goal states given to it are q'_start and q'_goal (the thesis's
/// "the start and goal configurations ... must lie already in B_k"). On any other space it is a
/// plain RRT-Connect.
///
/// Stop criteria (Alg 2 line 3): the termination condition (polled every iteration and every
/// CONNECT step), `max_iterations` and `max_tree_nodes` (0 = no limit): fixed budgets make a run
/// reproducible given the sampler's seed.
///
/// Parameters (declareParam): "range" ε (state-space units; for B_k rad, as z and q distances
/// agree), 0 = 0.2 x the space's maximum extent (OMPL's rule for RRTConnect); "max_iterations";
/// "max_tree_nodes".
class ZosRrtConnect : public ompl::base::Planner, public PlannerCounters {
 public:
  explicit ZosRrtConnect(const ompl::base::SpaceInformationPtr& si);
  ~ZosRrtConnect() override;

  ompl::base::PlannerStatus solve(const ompl::base::PlannerTerminationCondition& ptc) override;
  void clear() override;
  void setup() override;
  void getPlannerData(ompl::base::PlannerData& data) const override;

  void setRange(double range) { range_ = range; }
  double getRange() const { return range_; }
  void setMaxIterations(unsigned int n) { max_iterations_ = n; }
  unsigned int getMaxIterations() const { return max_iterations_; }
  void setMaxTreeNodes(unsigned int n) { max_tree_nodes_ = n; }
  unsigned int getMaxTreeNodes() const { return max_tree_nodes_; }

  /// Iterations of Alg 2's loop in the last solve().
  std::uint64_t iterations() const override { return trees_.stats().iterations; }
  /// Nodes in both trees.
  std::size_t tree_nodes() const override { return trees_.num_nodes(); }
  /// EXTEND calls of the last solve() and how many added a node.
  std::uint64_t extend_calls() const { return trees_.stats().extend_calls; }
  std::uint64_t extend_successes() const { return trees_.stats().extend_successes; }

 private:
  using Motion = BidirectionalTrees::Motion;

  /// Alg 3. Returns the new motion, the nearest one itself when it already is q_target, or nullptr
  /// when the step collides. `reached` tells whether q_new = q_target.
  Motion* Extend(BidirectionalTrees::Side tree, const Motion& target, bool& reached);

  double range_ = 0.0;
  unsigned int max_iterations_ = 0;
  unsigned int max_tree_nodes_ = 0;
  double step_ = 0.0;  // ε in use
  BidirectionalTrees trees_;
  ompl::base::StateSamplerPtr sampler_;
  ompl::base::State* xstate_ = nullptr;
};

}  // namespace synergos::planning
