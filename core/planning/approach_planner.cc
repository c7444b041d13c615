#include "core/planning/approach_planner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/tools/config/SelfConfig.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/planning/query.h"

namespace ob = ompl::base;

namespace synergos::planning {

struct ApproachPlanner::Motion {
  ob::State* state = nullptr;
  Eigen::VectorXd q;
  Motion* parent = nullptr;
};

ApproachLayout MakeApproachLayout(const robot::RobotModel& model, const robot::Group& group,
                                  const ApproachOptions& options) {
  if (!options.sector_tree) throw InvalidArgument("approach.sector_tree", "the approach planner needs a sector tree");
  if (!(std::isfinite(options.base_range) && options.base_range > 0)) {
    throw InvalidArgument("approach.base_range", "expected ε_χ > 0 in m, got " + std::to_string(options.base_range));
  }
  if (!(std::isfinite(options.upper_body_range) && options.upper_body_range >= 0)) {
    throw InvalidArgument("approach.upper_body_range",
                          "expected ε_θ >= 0 in rad, got " + std::to_string(options.upper_body_range));
  }
  const robot::Group* upper = nullptr;
  try {
    upper = &model.FindGroup(options.upper_body_group);
  } catch (const NotFound&) {
    throw InvalidArgument("approach.upper_body_group", "no group \"" + options.upper_body_group + "\"");
  }
  auto index_in_group = [&](int variable) {
    const auto it = std::find(group.variables.begin(), group.variables.end(), variable);
    return it == group.variables.end() ? -1 : static_cast<int>(it - group.variables.begin());
  };
  ApproachLayout layout;
  layout.base_x = index_in_group(model.FindVariable("base_x_joint"));
  layout.base_y = index_in_group(model.FindVariable("base_y_joint"));
  if (layout.base_x < 0 || layout.base_y < 0) {
    throw InvalidArgument("group", "the approach planner needs base_x_joint and base_y_joint in group " + group.name);
  }
  for (int v : upper->variables) {
    const int i = index_in_group(v);
    if (i < 0 || i == layout.base_x || i == layout.base_y) {
      throw InvalidArgument("approach.upper_body_group", "group " + options.upper_body_group +
                                                             " is not inside the planning group " + group.name +
                                                             " (without the base x, y)");
    }
    layout.upper_body.push_back(i);
    layout.upper_body_continuous.push_back(model.variables()[static_cast<std::size_t>(v)].topology ==
                                           robot::Topology::kContinuous);
  }
  for (int i = 0; i < static_cast<int>(group.variables.size()); ++i) {
    if (i != layout.base_x && i != layout.base_y &&
        std::find(layout.upper_body.begin(), layout.upper_body.end(), i) == layout.upper_body.end()) {
      layout.others.push_back(i);
    }
  }
  const synergy::SectorTree& tree = *options.sector_tree;
  if (tree.dimension() != static_cast<int>(layout.upper_body.size())) {
    throw InvalidArgument("approach.sector_tree",
                          "expected bases over the " + std::to_string(layout.upper_body.size()) +
                              " coordinates of " + options.upper_body_group + ", got " +
                              std::to_string(tree.dimension()));
  }
  for (int leaf = 0; leaf < tree.num_leaves(); ++leaf) {
    layout.leaf_boxes.push_back(std::make_shared<synergy::SynergyBox>(tree.LeafBasis(leaf), options.box));
  }
  return layout;
}

void ValidateApproachRequest(const robot::RobotModel& model, const robot::Group& group, const PlanningRequest& r) {
  (void)MakeApproachLayout(model, group, r.approach);
}

std::shared_ptr<ApproachPlanner> MakeApproachPlanner(const PlanningRequest& r, const robot::RobotModel& model,
                                                     const robot::Group& group, const ob::SpaceInformationPtr& si,
                                                     const GroupValuesMap& map, unsigned int budget) {
  auto layout = std::make_shared<const ApproachLayout>(MakeApproachLayout(model, group, r.approach));
  auto p = std::make_shared<ApproachPlanner>(si, map, layout, r.approach.sector_tree, r.approach.table_pose);
  p->setBaseRange(r.approach.base_range);
  p->setUpperBodyRange(r.approach.upper_body_range > 0 ? r.approach.upper_body_range
                                                       : (r.params.range > 0 ? r.params.range : 1.0));
  p->setMaxIterations(budget);
  return p;
}

ApproachPlanner::ApproachPlanner(const ob::SpaceInformationPtr& si, const GroupValuesMap& map,
                                 std::shared_ptr<const ApproachLayout> layout,
                                 std::shared_ptr<const synergy::SectorTree> sector_tree,
                                 const Eigen::Vector3d& table_pose)
    : ob::Planner(si, "Approach"), map_(map), layout_(std::move(layout)), tree_(std::move(sector_tree)),
      table_pose_(table_pose) {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  declareParam<double>("base_range", this, &ApproachPlanner::setBaseRange, &ApproachPlanner::getBaseRange,
                       "0.:0.01:10.");
  declareParam<double>("upper_body_range", this, &ApproachPlanner::setUpperBodyRange,
                       &ApproachPlanner::getUpperBodyRange, "0.:0.01:10.");
  declareParam<unsigned int>("max_iterations", this, &ApproachPlanner::setMaxIterations,
                             &ApproachPlanner::getMaxIterations, "0:1000:10000000");
}

ApproachPlanner::~ApproachPlanner() {
  FreeMemory();
}

void ApproachPlanner::setup() {
  ob::Planner::setup();
  auto distance = [this](const Motion* a, const Motion* b) { return si_->distance(a->state, b->state); };
  for (Tree* t : {&start_tree_, &goal_tree_}) {
    if (!*t) t->reset(ompl::tools::SelfConfig::getDefaultNearestNeighbors<Motion*>(this));
    (*t)->setDistanceFunction(distance);
  }
}

void ApproachPlanner::FreeMemory() {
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
}

void ApproachPlanner::clear() {
  ob::Planner::clear();
  sampler_.reset();
  FreeMemory();
  if (start_tree_) start_tree_->clear();
  if (goal_tree_) goal_tree_->clear();
  connection_ = {nullptr, nullptr};
  iterations_ = extend_calls_ = extend_successes_ = 0;
}

std::size_t ApproachPlanner::tree_nodes() const {
  return (start_tree_ ? start_tree_->size() : 0) + (goal_tree_ ? goal_tree_->size() : 0);
}

Eigen::VectorXd ApproachPlanner::Steer(const Eigen::VectorXd& q_near, const Eigen::VectorXd& q_target) const {
  const ApproachLayout& L = *layout_;
  Eigen::VectorXd q_new = q_near;
  // Line 2: χ_new = χ_near + min(ε_χ, |Δχ|) Δχ / |Δχ|.
  const Eigen::Vector2d chi_near(q_near[L.base_x], q_near[L.base_y]);
  const Eigen::Vector2d d_chi = Eigen::Vector2d(q_target[L.base_x], q_target[L.base_y]) - chi_near;
  const double n_chi = d_chi.norm();
  const Eigen::Vector2d chi_new = n_chi > base_range_ ? Eigen::Vector2d(chi_near + (base_range_ / n_chi) * d_chi)
                                                      : Eigen::Vector2d(chi_near + d_chi);
  q_new[L.base_x] = chi_new.x();
  q_new[L.base_y] = chi_new.y();
  // Line 3: Δθ = PROJECT(θ_target, B_k(χ_new)) - θ_near, continuous coordinates the shorter way.
  const synergy::SynergyBox& box =
      *L.leaf_boxes[static_cast<std::size_t>(tree_->LeafIndexAt(synergy::BaseInTableFrame(chi_new, table_pose_)))];
  const int m = static_cast<int>(L.upper_body.size());
  Eigen::VectorXd theta_target(m);
  for (int i = 0; i < m; ++i) theta_target[i] = q_target[L.upper_body[static_cast<std::size_t>(i)]];
  const Eigen::VectorXd proj = box.Project(AlignToBox(theta_target, box, L.upper_body_continuous));
  const int rest = static_cast<int>(L.others.size());
  Eigen::VectorXd delta(m + rest);
  for (int i = 0; i < m; ++i) {
    const double d = proj[i] - q_near[L.upper_body[static_cast<std::size_t>(i)]];
    delta[i] = L.upper_body_continuous[static_cast<std::size_t>(i)] ? WrapToPi(d) : d;
  }
  for (int i = 0; i < rest; ++i) {
    const int g = L.others[static_cast<std::size_t>(i)];
    delta[m + i] = q_target[g] - q_near[g];
  }
  // Line 4: θ_new = θ_near + min(ε_θ, |Δθ|) Δθ / |Δθ|.
  const double n_theta = delta.norm();
  if (n_theta > upper_body_range_) delta *= upper_body_range_ / n_theta;
  for (int i = 0; i < m; ++i) q_new[L.upper_body[static_cast<std::size_t>(i)]] += delta[i];
  for (int i = 0; i < rest; ++i) q_new[L.others[static_cast<std::size_t>(i)]] += delta[m + i];
  return q_new;
}

ApproachPlanner::Motion* ApproachPlanner::Extend(Tree& tree, const Eigen::VectorXd& target, bool& reached) {
  ++extend_calls_;
  const ApproachLayout& L = *layout_;
  Motion query;
  query.state = si_->allocState();
  map_.FromGroupValues(target, query.state);
  Motion* near = tree->nearest(&query);  // line 1
  si_->freeState(query.state);
  // Deviation (see the header): within ε_χ and ε_θ the target itself.
  const Eigen::Vector2d d_chi(target[L.base_x] - near->q[L.base_x], target[L.base_y] - near->q[L.base_y]);
  double d_rest = 0.0;
  for (std::size_t i = 0; i < L.upper_body.size(); ++i) {
    const int g = L.upper_body[i];
    const double d = target[g] - near->q[g];
    d_rest += std::pow(L.upper_body_continuous[i] ? WrapToPi(d) : d, 2);
  }
  for (int g : L.others) d_rest += std::pow(target[g] - near->q[g], 2);
  reached = d_chi.norm() <= base_range_ && std::sqrt(d_rest) <= upper_body_range_;
  const Eigen::VectorXd q_new = reached ? target : Steer(near->q, target);  // lines 2-5
  auto* motion = new Motion;
  motion->state = si_->allocState();
  map_.FromGroupValues(q_new, motion->state);
  // Lines 6-10: the validator checks the limits and the states of the straight motion.
  if (si_->distance(near->state, motion->state) <= 1e-12 || !si_->checkMotion(near->state, motion->state)) {
    si_->freeState(motion->state);
    delete motion;
    return nullptr;
  }
  ++extend_successes_;
  motion->q = q_new;
  motion->parent = near;
  tree->add(motion);
  return motion;
}

ob::PlannerStatus ApproachPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  const int n = map_.group_size();
  auto add_root = [&](Tree& tree, const ob::State* st) {
    auto* m = new Motion;
    m->state = si_->allocState();
    si_->copyState(m->state, st);
    m->q.resize(n);
    map_.ToGroupValues(st, m->q);
    tree->add(m);
  };
  while (const ob::State* st = pis_.nextStart()) add_root(start_tree_, st);
  if (start_tree_->size() == 0) return ob::PlannerStatus::INVALID_START;
  if (goal_tree_->size() == 0) {
    if (const ob::State* st = pis_.nextGoal(ptc)) add_root(goal_tree_, st);
  }
  if (goal_tree_->size() == 0) return ob::PlannerStatus::INVALID_GOAL;
  if (!sampler_) sampler_ = si_->allocStateSampler();
  ob::State* rand_state = si_->allocState();
  Eigen::VectorXd q_rand(n);
  iterations_ = extend_calls_ = extend_successes_ = 0;
  Tree* tree_a = &start_tree_;
  Tree* tree_b = &goal_tree_;
  bool solved = false;
  while (!ptc) {
    if (max_iterations_ > 0 && iterations_ >= max_iterations_) break;
    ++iterations_;
    sampler_->sampleUniform(rand_state);
    map_.ToGroupValues(rand_state, q_rand);
    bool reached = false;
    Motion* q_new = Extend(*tree_a, q_rand, reached);
    if (q_new != nullptr) {
      // CONNECT (Alg 4) with the same EXTEND; ptc polled per step.
      Motion* bridge = nullptr;
      for (;;) {
        if (ptc) break;
        bool hit = false;
        Motion* m = Extend(*tree_b, q_new->q, hit);
        if (m == nullptr) break;
        if (hit) {
          bridge = m;
          break;
        }
      }
      if (bridge != nullptr) {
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
    std::swap(tree_a, tree_b);
  }
  si_->freeState(rand_state);
  return solved ? ob::PlannerStatus::EXACT_SOLUTION : ob::PlannerStatus::TIMEOUT;
}

void ApproachPlanner::getPlannerData(ob::PlannerData& data) const {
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
      data.addEdge(ob::PlannerDataVertex(m->state, 2), ob::PlannerDataVertex(m->parent->state, 2));
    }
  }
}

}  // namespace synergos::planning
