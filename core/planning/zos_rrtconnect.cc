#include "core/planning/zos_rrtconnect.h"

#include <ompl/base/goals/GoalSampleableRegion.h>

namespace ob = ompl::base;

namespace synergos::planning {

ZosRrtConnect::ZosRrtConnect(const ob::SpaceInformationPtr& si)
    : ob::Planner(si, "ZOS-RRTConnect"), trees_(si) {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  declareParam<double>("range", this, &ZosRrtConnect::setRange, &ZosRrtConnect::getRange, "0.:1.:10000.");
  declareParam<unsigned int>("max_iterations", this, &ZosRrtConnect::setMaxIterations,
                             &ZosRrtConnect::getMaxIterations, "0:1000:10000000");
  declareParam<unsigned int>("max_tree_nodes", this, &ZosRrtConnect::setMaxTreeNodes,
                             &ZosRrtConnect::getMaxTreeNodes, "0:1000:10000000");
}

ZosRrtConnect::~ZosRrtConnect() {
  if (xstate_ != nullptr) si_->freeState(xstate_);
}

void ZosRrtConnect::setup() {
  ob::Planner::setup();
  // ε: the thesis gives no value; OMPL's RRTConnect default is 0.2 x the maximum extent.
  step_ = range_ > 0 ? range_ : 0.2 * si_->getMaximumExtent();
  trees_.Setup(this);
}

void ZosRrtConnect::clear() {
  ob::Planner::clear();
  sampler_.reset();
  trees_.Clear();
  if (xstate_ != nullptr) {
    si_->freeState(xstate_);
    xstate_ = nullptr;
  }
}

ZosRrtConnect::Motion* ZosRrtConnect::Extend(BidirectionalTrees::Side tree, const Motion& target,
                                             bool& reached) {
  // Alg 3 line 1: q_near.
  Motion* near = trees_.Nearest(tree, target);
  const double d = si_->distance(near->state, target.state);
  if (d <= 1e-12) {
    reached = true;
    return near;
  }
  // Line 2: one step of at most ε towards q_target.
  const ob::State* q_new = target.state;
  reached = true;
  if (d > step_) {
    si_->getStateSpace()->interpolate(near->state, target.state, step_ / d, xstate_);
    q_new = xstate_;
    reached = false;
  }
  // Lines 3-7: keep the segment only when it is collision-free (the validator checks q_new and the
  // states between; q_near is in the tree, hence valid).
  if (!si_->checkMotion(near->state, q_new)) return nullptr;
  ob::State* state = si_->allocState();
  si_->copyState(state, q_new);
  return trees_.Add(tree, near, state);
}

ob::PlannerStatus ZosRrtConnect::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  using Trees = BidirectionalTrees;

  // Alg 2 lines 1-2: T_A rooted at q'_start, T_B at q'_goal.
  while (const ob::State* st = pis_.nextStart()) trees_.AddRoot(Trees::kStart, st, -1);
  if (trees_.size(Trees::kStart) == 0) return ob::PlannerStatus::INVALID_START;
  if (trees_.size(Trees::kGoal) == 0) {
    if (const ob::State* st = pis_.nextGoal(ptc)) trees_.AddRoot(Trees::kGoal, st, 0);
  }
  if (trees_.size(Trees::kGoal) == 0) return ob::PlannerStatus::INVALID_GOAL;

  if (!sampler_) sampler_ = si_->allocStateSampler();
  if (xstate_ == nullptr) xstate_ = si_->allocState();
  auto extend = [this](Trees::Side tree, const Motion& target, bool& reached) {
    return Extend(tree, target, reached);
  };
  // Lines 3-8: stop criteria, q_rand (line 4; in B_k when the space is BkStateSpace), EXTEND (line
  // 5), CONNECT (Alg 4, line 6), PATH(T_A, T_B) (line 7; q_new and the bridge hold the same
  // configuration), swap (line 8).
  auto path = trees_.Grow(ptc, {max_iterations_, max_tree_nodes_}, Trees::Connection::kGreedy,
                          Trees::UniformSample(*sampler_), extend);
  if (!path) return ob::PlannerStatus::TIMEOUT;
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void ZosRrtConnect::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  // Goal-tree edges point towards the goal root, as the path runs; plus the edge where the trees met.
  trees_.GetPlannerData(data, true);
}

}  // namespace synergos::planning
