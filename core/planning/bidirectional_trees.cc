#include "core/planning/bidirectional_trees.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/StateSampler.h>
#include <ompl/tools/config/SelfConfig.h>

#include <utility>
#include <vector>

namespace ob = ompl::base;

namespace synergos::planning {

BidirectionalTrees::Sample BidirectionalTrees::UniformSample(ob::StateSampler& sampler,
                                                             const GroupValuesMap* map) {
  return [&sampler, map](Motion& q_rand) {
    sampler.sampleUniform(q_rand.state);
    if (map == nullptr) return;
    q_rand.q.resize(map->group_size());
    map->ToGroupValues(q_rand.state, q_rand.q);
  };
}

void BidirectionalTrees::Setup(const ob::Planner* planner,
                               std::function<double(const Motion*, const Motion*)> distance) {
  if (!distance) {
    ob::SpaceInformation* si = si_.get();
    distance = [si](const Motion* a, const Motion* b) { return si->distance(a->state, b->state); };
  }
  for (auto& t : trees_) {
    if (!t) t.reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(planner));
    t->setDistanceFunction(distance);
  }
}

void BidirectionalTrees::FreeMemory() {
  std::vector<Motion*> motions;
  for (auto& t : trees_) {
    if (!t) continue;
    motions.clear();
    t->list(motions);
    for (Motion* m : motions) {
      if (m->state != nullptr) si_->freeState(m->state);
      delete m;
    }
  }
}

void BidirectionalTrees::Clear() {
  FreeMemory();
  for (auto& t : trees_) {
    if (t) t->clear();
  }
  connection_ = {nullptr, nullptr};
  stats_ = TreeStats();
}

BidirectionalTrees::Motion* BidirectionalTrees::AddRoot(Side side, const ob::State* state, int root,
                                                        const GroupValuesMap* map) {
  auto* m = new Motion;
  m->state = si_->allocState();
  si_->copyState(m->state, state);
  if (map != nullptr) {
    m->q.resize(map->group_size());
    map->ToGroupValues(state, m->q);
  }
  m->root = root;
  tree(side).add(m);
  return m;
}

BidirectionalTrees::Motion* BidirectionalTrees::Add(Side side, Motion* parent, ob::State* state,
                                                    Eigen::VectorXd q) {
  ++stats_.extend_successes;
  auto* m = new Motion;
  m->state = state;
  m->q = std::move(q);
  m->parent = parent;
  m->root = parent->root;
  tree(side).add(m);
  return m;
}

BidirectionalTrees::Motion* BidirectionalTrees::CountedExtend(Side side, const Motion& target, bool& reached,
                                                              const Extend& extend) {
  ++stats_.extend_calls;
  return extend(side, target, reached);
}

std::shared_ptr<ompl::geometric::PathGeometric> BidirectionalTrees::Grow(
    const ob::PlannerTerminationCondition& ptc, const Budget& budget, Connection connection,
    const Sample& sample, const Extend& extend) {
  stats_ = TreeStats();
  Motion q_rand;
  q_rand.state = si_->allocState();
  std::shared_ptr<ompl::geometric::PathGeometric> path;
  Side a = kStart;
  while (!ptc) {
    if (budget.max_iterations > 0 && stats_.iterations >= budget.max_iterations) break;
    if (budget.max_tree_nodes > 0 && num_nodes() >= budget.max_tree_nodes) break;
    ++stats_.iterations;
    sample(q_rand);
    bool reached = false;
    Motion* q_new = CountedExtend(a, q_rand, reached, extend);
    Motion* meet_a = nullptr;  // the meeting nodes in tree a and in the other tree
    Motion* meet_b = nullptr;
    if (connection == Connection::kGreedy) {
      while (q_new != nullptr && !ptc) {
        bool hit = false;
        Motion* m = CountedExtend(Other(a), *q_new, hit, extend);
        if (m == nullptr) break;
        if (hit) {
          meet_a = q_new;
          meet_b = m;
          break;
        }
      }
    } else {
      Motion* other = nullptr;  // the node of the other tree that q_new was steered to
      while (q_new != nullptr) {
        if (other != nullptr && reached) {  // V_a ∩ V_b ≠ ∅
          meet_a = q_new;
          meet_b = other;
          break;
        }
        if (ptc) break;
        a = Other(a);
        other = q_new;
        q_new = CountedExtend(a, *other, reached, extend);
      }
    }
    if (meet_a != nullptr) {
      path = a == kStart ? Path(meet_a, meet_b) : Path(meet_b, meet_a);
      break;
    }
    a = Other(a);
  }
  si_->freeState(q_rand.state);
  return path;
}

std::shared_ptr<ompl::geometric::PathGeometric> BidirectionalTrees::Path(Motion* from_start,
                                                                         Motion* from_goal) {
  connection_ = {from_start, from_goal};
  std::vector<Motion*> head;
  for (Motion* m = from_start; m != nullptr; m = m->parent) head.push_back(m);
  auto path = std::make_shared<ompl::geometric::PathGeometric>(si_);
  for (auto it = head.rbegin(); it != head.rend(); ++it) path->append((*it)->state);
  for (Motion* m = from_goal->parent; m != nullptr; m = m->parent) path->append(m->state);
  return path;
}

void BidirectionalTrees::GetPlannerData(ob::PlannerData& data, bool connection_edge) const {
  std::vector<Motion*> motions;
  if (trees_[kStart]) trees_[kStart]->list(motions);
  for (const Motion* m : motions) {
    if (m->parent == nullptr) {
      data.addStartVertex(ob::PlannerDataVertex(m->state, 1));
    } else {
      data.addEdge(ob::PlannerDataVertex(m->parent->state, 1), ob::PlannerDataVertex(m->state, 1));
    }
  }
  motions.clear();
  if (trees_[kGoal]) trees_[kGoal]->list(motions);
  for (const Motion* m : motions) {
    if (m->parent == nullptr) {
      data.addGoalVertex(ob::PlannerDataVertex(m->state, 2));
    } else {
      data.addEdge(ob::PlannerDataVertex(m->state, 2), ob::PlannerDataVertex(m->parent->state, 2));
    }
  }
  if (connection_edge && connection_.first != nullptr && connection_.second != nullptr &&
      connection_.second->parent != nullptr) {
    data.addEdge(data.vertexIndex(connection_.first->state),
                 data.vertexIndex(connection_.second->parent->state));
  }
}

}  // namespace synergos::planning
