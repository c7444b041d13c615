#include "core/planning/hand_arm_planner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/ScopedState.h>
#include <ompl/base/goals/GoalStates.h>

#include <algorithm>
#include <cmath>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/ik/ur5.h"
#include "core/robot/kinematics.h"

namespace ob = ompl::base;

namespace synergos::planning {
namespace {

int IndexIn(const robot::Group& group, int variable) {
  const auto it = std::find(group.variables.begin(), group.variables.end(), variable);
  return it == group.variables.end() ? -1 : static_cast<int>(it - group.variables.begin());
}

std::vector<int> SubgroupIndices(const robot::RobotModel& model, const robot::Group& group, const std::string& sub,
                                 const std::string& field) {
  const robot::Group* g = nullptr;
  try {
    g = &model.FindGroup(sub);
  } catch (const NotFound&) {
    throw InvalidArgument(field, "no group \"" + sub + "\"");
  }
  std::vector<int> out;
  for (int v : g->variables) {
    const int i = IndexIn(group, v);
    if (i < 0) throw InvalidArgument(field, "group " + sub + " is not inside the planning group " + group.name);
    out.push_back(i);
  }
  return out;
}

}  // namespace

GraspGoals GraspGoalConfigurations(const robot::RobotModelPtr& model, const std::string& group_name,
                                   const std::string& arm_group, const std::string& hand_group,
                                   const Eigen::VectorXd& state, const std::vector<GraspTarget>& targets,
                                   int solutions_per_grasp) {
  if (solutions_per_grasp < 1) {
    throw InvalidArgument("solutions_per_grasp", "expected >= 1, got " + std::to_string(solutions_per_grasp));
  }
  const robot::RobotModel& robot = *model;
  const robot::Group& group = robot.FindGroup(group_name);
  const robot::Group& arm = robot.FindGroup(arm_group);
  const std::vector<int> arm_idx = SubgroupIndices(robot, group, arm_group, "group");
  const std::vector<int> hand_idx = SubgroupIndices(robot, group, hand_group, "group");
  if (arm_idx.size() != 6) throw InvalidArgument("group", "arm group " + arm_group + " must have 6 joints");
  const std::string side = arm_group.substr(0, arm_group.find('_'));
  robot::Kinematics kin(model);
  const Eigen::Isometry3d arm_base = kin.LinkPose(state, robot.FindLink(side + "_arm_base_link"));
  ik::Ur5IkOptions options;
  ik::Vector6d seed;
  for (int j = 0; j < 6; ++j) {
    const robot::Variable& v = robot.variables()[static_cast<std::size_t>(arm.variables[static_cast<std::size_t>(j)])];
    options.lower[j] = v.limits.lower;
    options.upper[j] = v.limits.upper;
    seed[j] = state[arm.variables[static_cast<std::size_t>(j)]];
  }
  options.seed = seed;
  const Eigen::VectorXd base_values = robot.GetGroupValues(group, state);
  GraspGoals out;
  for (std::size_t t = 0; t < targets.size(); ++t) {
    const GraspTarget& target = targets[t];
    if (target.hand.size() != static_cast<Eigen::Index>(hand_idx.size())) {
      throw InvalidArgument("targets", target.name + ": expected " + std::to_string(hand_idx.size()) +
                                           " hand values, got " + std::to_string(target.hand.size()));
    }
    Eigen::Isometry3d local = arm_base.inverse() * target.flange_world;
    local.linear() = Eigen::Quaterniond(local.linear()).normalized().toRotationMatrix();
    const ik::Ur5IkResult result = ik::SolveUr5Ik(local, options);
    if (result.status != ik::Ur5IkStatus::kSolved || result.solutions.empty()) {
      out.rejected.push_back(target.name + ": " + ik::ToString(result.status));
      continue;
    }
    std::vector<std::pair<double, ik::Vector6d>> ranked;
    for (const ik::Ur5IkSolution& s : result.solutions) {
      ik::Vector6d q = s.q;
      for (int j = 0; j < 6; ++j) {  // the 2π copy nearest the seed inside the limits
        const double k = std::round((seed[j] - q[j]) / kTwoPi);
        for (double c : {k, k - 1, k + 1}) {
          const double v = q[j] + c * kTwoPi;
          if (v >= options.lower[j] && v <= options.upper[j] && std::abs(v - seed[j]) < std::abs(q[j] - seed[j]) + 1e-12) {
            q[j] = v;
          }
        }
      }
      ranked.emplace_back((q - seed).squaredNorm(), q);
    }
    std::stable_sort(ranked.begin(), ranked.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
    for (int s = 0; s < solutions_per_grasp && s < static_cast<int>(ranked.size()); ++s) {
      Eigen::VectorXd q = base_values;
      for (int j = 0; j < 6; ++j) q[arm_idx[static_cast<std::size_t>(j)]] = ranked[static_cast<std::size_t>(s)].second[j];
      for (std::size_t h = 0; h < hand_idx.size(); ++h) q[hand_idx[h]] = target.hand[static_cast<Eigen::Index>(h)];
      out.configurations.push_back(q);
      out.families.push_back(target.family);
      out.target.push_back(static_cast<int>(t));
    }
  }
  return out;
}

void ValidateHandArmRequest(const robot::RobotModel& model, const robot::Group& group, const PlanningRequest& r) {
  const HandArmOptions& o = r.hand_arm;
  const std::vector<int> hand = SubgroupIndices(model, group, o.hand_group, "hand_arm.hand_group");
  const int m = static_cast<int>(hand.size());
  auto check_box = [&](const synergy::SynergyBox* box, const std::string& field) {
    if (box != nullptr && box->ambient_dimension() != m) {
      throw InvalidArgument(field, "expected a box over the " + std::to_string(m) + " coordinates of " +
                                       o.hand_group + ", got " + std::to_string(box->ambient_dimension()));
    }
  };
  check_box(o.pregrasp_box.get(), "hand_arm.pregrasp_box");
  for (std::size_t f = 0; f < o.family_boxes.size(); ++f) {
    check_box(o.family_boxes[f].get(), "hand_arm.family_boxes[" + std::to_string(f) + "]");
  }
  if (!r.goal.finite()) {
    throw InvalidArgument("goal", "the hand-arm planner roots one tree at each goal: expected a finite list");
  }
  if (o.goal_families.size() != r.goal.configurations.size()) {
    throw InvalidArgument("hand_arm.goal_families", "expected one family per goal configuration (" +
                                                        std::to_string(r.goal.configurations.size()) + "), got " +
                                                        std::to_string(o.goal_families.size()));
  }
  for (int f : o.goal_families) {
    if (f < 1) throw InvalidArgument("hand_arm.goal_families", "expected families >= 1, got " + std::to_string(f));
  }
}

std::shared_ptr<HandArmPlanner> MakeHandArmPlanner(const PlanningRequest& r, const robot::RobotModel& model,
                                                   const robot::Group& group, const ob::SpaceInformationPtr& si,
                                                   const GroupValuesMap& map, ob::ProblemDefinition& pdef,
                                                   unsigned int budget) {
  auto goals = std::make_shared<ob::GoalStates>(si);
  ob::ScopedState<> s(si->getStateSpace());
  for (const Eigen::VectorXd& q : r.goal.configurations) {
    map.FromGroupValues(q, s.get());
    goals->addState(s);
  }
  pdef.setGoal(goals);
  auto p = std::make_shared<HandArmPlanner>(si, map, SubgroupIndices(model, group, r.hand_arm.hand_group, "hand_arm"),
                                            r.hand_arm.pregrasp_box, r.hand_arm.family_boxes, r.hand_arm.goal_families);
  p->setRange(r.params.range > 0 ? r.params.range : 1.0);
  p->setMaxIterations(budget);
  return p;
}

HandArmPlanner::HandArmPlanner(const ob::SpaceInformationPtr& si, const GroupValuesMap& map,
                               std::vector<int> hand_indices, std::shared_ptr<const synergy::SynergyBox> pregrasp_box,
                               std::vector<std::shared_ptr<const synergy::SynergyBox>> family_boxes,
                               std::vector<int> root_families)
    : ob::Planner(si, "HandArm"), map_(map), hand_(std::move(hand_indices)), pregrasp_box_(std::move(pregrasp_box)),
      family_boxes_(std::move(family_boxes)), root_families_(std::move(root_families)), trees_(si) {
  specs_.recognizedGoal = ob::GOAL_STATES;
  specs_.multithreaded = false;
  specs_.directed = true;
  declareParam<double>("range", this, &HandArmPlanner::setRange, &HandArmPlanner::getRange, "0.:0.01:100.");
  declareParam<unsigned int>("max_iterations", this, &HandArmPlanner::setMaxIterations,
                             &HandArmPlanner::getMaxIterations, "0:1000:10000000");
}

HandArmPlanner::~HandArmPlanner() = default;

void HandArmPlanner::setup() {
  ob::Planner::setup();
  // The thesis's |q_target - q_near|: Euclidean in group coordinates (its EXTEND steps measure it).
  trees_.Setup(this, [](const Motion* a, const Motion* b) { return (a->q - b->q).norm(); });
}

void HandArmPlanner::clear() {
  ob::Planner::clear();
  sampler_.reset();
  trees_.Clear();
}

const synergy::SynergyBox* HandArmPlanner::BoxOfRoot(int root) const {
  if (root < 0) return pregrasp_box_.get();
  const int family = root < static_cast<int>(root_families_.size()) ? root_families_[static_cast<std::size_t>(root)] : 0;
  if (family < 1 || family > static_cast<int>(family_boxes_.size())) return nullptr;
  return family_boxes_[static_cast<std::size_t>(family - 1)].get();
}

// Node tags: -1 for the start tree, else the goal state index of the tree's root.
HandArmPlanner::Motion* HandArmPlanner::Extend(BidirectionalTrees::Side graph, const Eigen::VectorXd& target,
                                               bool& reached) {
  Motion query;
  query.q = target;
  Motion* near = trees_.Nearest(graph, query);  // line 1
  Eigen::VectorXd q_new;
  const double d = (target - near->q).norm();
  reached = d <= range_;
  if (reached) {
    q_new = target;  // lines 2-3
  } else {
    Eigen::VectorXd proj = target;  // line 5: the arm part stays, the hand part onto B_k(root)
    if (const synergy::SynergyBox* box = BoxOfRoot(near->root)) {
      Eigen::VectorXd h(static_cast<Eigen::Index>(hand_.size()));
      for (std::size_t i = 0; i < hand_.size(); ++i) h[static_cast<Eigen::Index>(i)] = target[hand_[i]];
      const Eigen::VectorXd hp = box->Project(h);
      for (std::size_t i = 0; i < hand_.size(); ++i) proj[hand_[i]] = hp[static_cast<Eigen::Index>(i)];
    }
    const Eigen::VectorXd dir = proj - near->q;  // line 6
    const double n = dir.norm();
    q_new = n > range_ ? Eigen::VectorXd(near->q + (range_ / n) * dir) : proj;
  }
  if ((q_new - near->q).norm() <= 1e-12) return nullptr;
  ob::State* state = si_->allocState();
  map_.FromGroupValues(q_new, state);
  if (!si_->checkMotion(near->state, state)) {  // line 7 (limits and collisions)
    si_->freeState(state);
    return nullptr;
  }
  return trees_.Add(graph, near, state, std::move(q_new));  // line 8
}

ob::PlannerStatus HandArmPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goals = dynamic_cast<ob::GoalStates*>(pdef_->getGoal().get());
  if (goals == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  using Trees = BidirectionalTrees;
  while (const ob::State* st = pis_.nextStart()) trees_.AddRoot(Trees::kStart, st, -1, &map_);  // line 1
  if (trees_.size(Trees::kStart) == 0) return ob::PlannerStatus::INVALID_START;
  if (trees_.size(Trees::kGoal) == 0) {  // lines 2-6: every collision-free grasp configuration is a root
    for (unsigned int i = 0; i < goals->getStateCount(); ++i) {
      const ob::State* st = goals->getState(i);
      if (si_->isValid(st)) trees_.AddRoot(Trees::kGoal, st, static_cast<int>(i), &map_);
    }
  }
  if (trees_.size(Trees::kGoal) == 0) return ob::PlannerStatus::INVALID_GOAL;
  if (!sampler_) sampler_ = si_->allocStateSampler();
  auto extend = [this](Trees::Side graph, const Motion& target, bool& reached) {
    return Extend(graph, target.q, reached);
  };
  // Lines 7-18: q_rand (line 8), EXTEND towards it (lines 9-10), then the less greedy connection
  // (lines 11-17).
  auto path = trees_.Grow(ptc, {max_iterations_, 0}, Trees::Connection::kAlternating,
                          Trees::UniformSample(*sampler_, &map_), extend);
  if (!path) return ob::PlannerStatus::TIMEOUT;         // line 19
  pdef_->addSolutionPath(path, false, 0.0, getName());  // line 13
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void HandArmPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  trees_.GetPlannerData(data, false);
}

}  // namespace synergos::planning
