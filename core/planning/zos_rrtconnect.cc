#include "core/planning/zos_rrtconnect.h"

#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>

#include <algorithm>
#include <vector>

namespace ob = ompl::base;

namespace synergos::planning {

struct ZosRrtConnect::Motion {
  ob::State* state = nullptr;
  Motion* parent = nullptr;
};

ZosRrtConnect::ZosRrtConnect(const ob::SpaceInformationPtr& si) : ob::Planner(si, "ZOS-RRTConnect") {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  declareParam<double>("range", this, &ZosRrtConnect::setRange, &ZosRrtConnect::getRange, "0.:1.:10000.");
  declareParam<unsigned int>("max_iterations", this, &ZosRrtConnect::setMaxIterations,
                             &ZosRrtConnect::getMaxIterations, "0:1000:10000000");
  declareParam<unsigned int>("max_tree_nodes", this, &ZosRrtConnect::setMaxTreeNodes,
                             &ZosRrtConnect::getMaxTreeNodes, "0:1000:10000000");
}

ZosRrtConnect::~ZosRrtConnect() {
  FreeMemory();
}

void ZosRrtConnect::setup() {
  ob::Planner::setup();
  // ε: the thesis gives no value; OMPL's RRTConnect default is 0.2 x the maximum extent.
  step_ = range_ > 0 ? range_ : 0.2 * si_->getMaximumExtent();
  auto distance = [this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); };
  if (!start_tree_) {
    start_tree_.reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
  }
  if (!goal_tree_) {
    goal_tree_.reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
  }
  start_tree_->setDistanceFunction(distance);
  goal_tree_->setDistanceFunction(distance);
}

void ZosRrtConnect::FreeMemory() {
  std::vector<Motion*> motions;
  for (Tree* t : {&start_tree_, &goal_tree_}) {
    if (!*t) continue;
    motions.clear();
    (*t)->list(motions);
    for (Motion* m : motions) {
      if (m->state != nullptr) si_->freeState(m->state);
      delete m;
    }
  }
  if (xstate_ != nullptr) {
    si_->freeState(xstate_);
    xstate_ = nullptr;
  }
}

void ZosRrtConnect::clear() {
  ob::Planner::clear();
  sampler_.reset();
  FreeMemory();
  if (start_tree_) start_tree_->clear();
  if (goal_tree_) goal_tree_->clear();
  connection_ = {nullptr, nullptr};
  iterations_ = 0;
}

std::size_t ZosRrtConnect::tree_nodes() const {
  return (start_tree_ ? start_tree_->size() : 0) + (goal_tree_ ? goal_tree_->size() : 0);
}

ZosRrtConnect::Motion* ZosRrtConnect::Extend(Tree& tree, const ob::State* target, bool& reached) {
  // Alg 3 line 1: q_near.
  Motion query;
  query.state = const_cast<ob::State*>(target);
  Motion* near = tree->nearest(&query);
  const double d = si_->distance(near->state, target);
  if (d <= 1e-12) {
    reached = true;
    return near;
  }
  // Line 2: one step of at most ε towards q_target.
  const ob::State* q_new = target;
  reached = true;
  if (d > step_) {
    si_->getStateSpace()->interpolate(near->state, target, step_ / d, xstate_);
    q_new = xstate_;
    reached = false;
  }
  // Lines 3-7: keep the segment only when it is collision-free (the validator checks q_new and the
  // states between; q_near is in the tree, hence valid).
  if (!si_->checkMotion(near->state, q_new)) return nullptr;
  auto* motion = new Motion;
  motion->state = si_->allocState();
  si_->copyState(motion->state, q_new);
  motion->parent = near;
  tree->add(motion);
  return motion;
}

ZosRrtConnect::Motion* ZosRrtConnect::Connect(Tree& tree, const ob::State* bridge,
                                              const ob::PlannerTerminationCondition& ptc) {
  // Alg 4: EXTEND towards q_bridge until it is reached or a step collides. NOTE: ptc is polled per
  // step (not in the thesis's pseudocode) so that a cancel reaches a long CONNECT promptly.
  for (;;) {
    if (ptc) return nullptr;
    bool reached = false;
    Motion* m = Extend(tree, bridge, reached);
    if (m == nullptr) return nullptr;
    if (reached) return m;
  }
}

ob::PlannerStatus ZosRrtConnect::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;

  // Alg 2 lines 1-2: T_A rooted at q'_start, T_B at q'_goal.
  while (const ob::State* st = pis_.nextStart()) {
    auto* m = new Motion;
    m->state = si_->allocState();
    si_->copyState(m->state, st);
    start_tree_->add(m);
  }
  if (start_tree_->size() == 0) return ob::PlannerStatus::INVALID_START;
  if (goal_tree_->size() == 0) {
    if (const ob::State* st = pis_.nextGoal(ptc)) {
      auto* m = new Motion;
      m->state = si_->allocState();
      si_->copyState(m->state, st);
      goal_tree_->add(m);
    }
  }
  if (goal_tree_->size() == 0) return ob::PlannerStatus::INVALID_GOAL;

  if (!sampler_) sampler_ = si_->allocStateSampler();
  if (xstate_ == nullptr) xstate_ = si_->allocState();
  ob::State* q_rand = si_->allocState();
  iterations_ = 0;
  Tree* tree_a = &start_tree_;
  Tree* tree_b = &goal_tree_;
  bool solved = false;

  // Line 3: stop criteria.
  while (!ptc) {
    if (max_iterations_ > 0 && iterations_ >= max_iterations_) break;
    if (max_tree_nodes_ > 0 && tree_nodes() >= max_tree_nodes_) break;
    ++iterations_;
    sampler_->sampleUniform(q_rand);  // line 4 (in B_k when the space is BkStateSpace)
    bool reached = false;
    Motion* q_new = Extend(*tree_a, q_rand, reached);  // line 5
    if (q_new != nullptr) {
      Motion* bridge = Connect(*tree_b, q_new->state, ptc);  // line 6
      if (bridge != nullptr) {
        // Line 7: PATH(T_A, T_B). q_new and bridge hold the same configuration.
        Motion* from_start = tree_a == &start_tree_ ? q_new : bridge;
        Motion* from_goal = tree_a == &start_tree_ ? bridge : q_new;
        connection_ = {from_start, from_goal};
        std::vector<Motion*> head;
        for (Motion* m = from_start; m != nullptr; m = m->parent) head.push_back(m);
        auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
        for (auto it = head.rbegin(); it != head.rend(); ++it) path->append((*it)->state);
        for (Motion* m = from_goal->parent; m != nullptr; m = m->parent) path->append(m->state);
        pdef_->addSolutionPath(path, false, 0.0, getName());
        solved = true;
        break;
      }
    }
    std::swap(tree_a, tree_b);  // line 8
  }
  si_->freeState(q_rand);
  return solved ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::TIMEOUT;
}

void ZosRrtConnect::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  std::vector<Motion*> motions;
  if (start_tree_) start_tree_->list(motions);
  for (const Motion* m : motions) {
    if (m->parent == nullptr) {
      data.addStartVertex(ob::PlannerDataVertex(m->state, 1));
    } else {
      data.addEdge(ob::PlannerDataVertex(m->parent->state, 1), ob::PlannerDataVertex(m->state, 1));
    }
  }
  motions.clear();
  if (goal_tree_) goal_tree_->list(motions);
  for (const Motion* m : motions) {
    if (m->parent == nullptr) {
      data.addGoalVertex(ob::PlannerDataVertex(m->state, 2));
    } else {
      // Goal-tree edges point towards the goal root, as the path runs.
      data.addEdge(ob::PlannerDataVertex(m->state, 2), ob::PlannerDataVertex(m->parent->state, 2));
    }
  }
  if (connection_.first != nullptr && connection_.second != nullptr &&
      connection_.second->parent != nullptr) {
    data.addEdge(data.vertexIndex(connection_.first->state),
                 data.vertexIndex(connection_.second->parent->state));
  }
}

}  // namespace synergos::planning
