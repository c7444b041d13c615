#include "core/planning/approach_planner.h"

#include <ompl/base/PlannerData.h>
#include <ompl/base/goals/GoalSampleableRegion.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "core/common/angles.h"
#include "core/common/error.h"
#include "core/planning/query.h"

namespace ob = ompl::base;

namespace synergos::planning {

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
      table_pose_(table_pose), trees_(si) {
  specs_.recognizedGoal = ob::GOAL_SAMPLEABLE_REGION;
  specs_.directed = true;
  declareParam<double>("base_range", this, &ApproachPlanner::setBaseRange, &ApproachPlanner::getBaseRange,
                       "0.:0.01:10.");
  declareParam<double>("upper_body_range", this, &ApproachPlanner::setUpperBodyRange,
                       &ApproachPlanner::getUpperBodyRange, "0.:0.01:10.");
  declareParam<unsigned int>("max_iterations", this, &ApproachPlanner::setMaxIterations,
                             &ApproachPlanner::getMaxIterations, "0:1000:10000000");
}

ApproachPlanner::~ApproachPlanner() = default;

void ApproachPlanner::setup() {
  ob::Planner::setup();
  trees_.Setup(this);
}

void ApproachPlanner::clear() {
  ob::Planner::clear();
  sampler_.reset();
  trees_.Clear();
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

ApproachPlanner::Motion* ApproachPlanner::Extend(BidirectionalTrees::Side side, const Eigen::VectorXd& target,
                                                 bool& reached) {
  const ApproachLayout& L = *layout_;
  Motion query;
  query.state = si_->allocState();
  map_.FromGroupValues(target, query.state);
  Motion* near = trees_.Nearest(side, query);  // line 1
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
  Eigen::VectorXd q_new = reached ? target : Steer(near->q, target);  // lines 2-5
  ob::State* state = si_->allocState();
  map_.FromGroupValues(q_new, state);
  // Lines 6-10: the validator checks the limits and the states of the straight motion.
  if (si_->distance(near->state, state) <= 1e-12 || !si_->checkMotion(near->state, state)) {
    si_->freeState(state);
    return nullptr;
  }
  return trees_.Add(side, near, state, std::move(q_new));
}

ob::PlannerStatus ApproachPlanner::solve(const ob::PlannerTerminationCondition& ptc) {
  checkValidity();
  auto* goal = dynamic_cast<ob::GoalSampleableRegion*>(pdef_->getGoal().get());
  if (goal == nullptr) return ob::PlannerStatus::UNRECOGNIZED_GOAL_TYPE;
  using Trees = BidirectionalTrees;
  while (const ob::State* st = pis_.nextStart()) trees_.AddRoot(Trees::kStart, st, -1, &map_);
  if (trees_.size(Trees::kStart) == 0) return ob::PlannerStatus::INVALID_START;
  if (trees_.size(Trees::kGoal) == 0) {
    if (const ob::State* st = pis_.nextGoal(ptc)) trees_.AddRoot(Trees::kGoal, st, 0, &map_);
  }
  if (trees_.size(Trees::kGoal) == 0) return ob::PlannerStatus::INVALID_GOAL;
  if (!sampler_) sampler_ = si_->allocStateSampler();
  // RRT-Connect (Alg 2) with CONNECT (Alg 4) by the same EXTEND.
  auto extend = [this](Trees::Side side, const Motion& target, bool& reached) {
    return Extend(side, target.q, reached);
  };
  auto path = trees_.Grow(ptc, {max_iterations_, 0}, Trees::Connection::kGreedy,
                          Trees::UniformSample(*sampler_, &map_), extend);
  if (!path) return ob::PlannerStatus::TIMEOUT;
  pdef_->addSolutionPath(path, false, 0.0, getName());
  return ob::PlannerStatus::EXACT_SOLUTION;
}

void ApproachPlanner::getPlannerData(ob::PlannerData& data) const {
  ob::Planner::getPlannerData(data);
  trees_.GetPlannerData(data, false);
}

}  // namespace synergos::planning
