#include "server/chapter5_plans.h"

#include <algorithm>
#include <cmath>
#include <memory>

#include "core/common/error.h"

namespace synergos::server {
namespace {

constexpr const char* kDefaultTableFrame = "table";
constexpr double kDefaultBaseStep = 0.3;  // m, ε_χ of Table 5.1
constexpr double kMaxStep = 10.0;
constexpr double kMinUpperBodyStep = 0.01;  // rad, as planner_params "range"
constexpr const char* kPregraspModel = "grasp_pregrasp";
constexpr const char* kFamilyModelPrefix = "grasp_family";

std::vector<std::string> JointNames(const robot::RobotModel& robot, const robot::Group& group) {
  std::vector<std::string> names;
  for (int v : group.variables) names.push_back(robot.variables()[static_cast<std::size_t>(v)].name);
  return names;
}

bool HasVariable(const robot::Group& group, int variable) {
  return std::find(group.variables.begin(), group.variables.end(), variable) != group.variables.end();
}

// The group a model's coordinates belong to, when the robot has it with the same joints in the same
// order; null otherwise.
const robot::Group* ModelGroup(const robot::RobotModel& robot, const ModelEntry& m) {
  for (const robot::Group& g : robot.groups()) {
    if (g.name == m.model.provenance.group_name) {
      return JointNames(robot, g) == m.model.provenance.joint_names ? &g : nullptr;
    }
  }
  return nullptr;
}

// A model's sector tree fits the approach planner in `group` when its coordinates are a group of the
// robot inside `group` that leaves base x and y out (they are χ, Algorithm 12).
bool FitsApproach(const robot::RobotModel& robot, const robot::Group& group, const ModelEntry& m,
                  std::string* why) {
  if (!m.model.sector_tree) {
    if (why) *why = "model '" + m.name + "' has no sector tree (Section 5.1.2)";
    return false;
  }
  const robot::Group* upper = ModelGroup(robot, m);
  if (upper == nullptr) {
    if (why) {
      *why = "model '" + m.name + "' was learned for group '" + m.model.provenance.group_name +
             "', which this robot does not have with the model's joints";
    }
    return false;
  }
  const int bx = robot.FindVariable("base_x_joint"), by = robot.FindVariable("base_y_joint");
  for (int v : upper->variables) {
    if (!HasVariable(group, v) || v == bx || v == by) {
      if (why) {
        *why = "model '" + m.name + "' spans group '" + upper->name +
               "', which is not inside the planning group '" + group.name + "' without the base x, y";
      }
      return false;
    }
  }
  return true;
}

// "table" frame of the sector tree: x, y and the yaw about z of a scene frame or object.
Eigen::Vector3d TableFramePose(const scene::Scene& scene, const std::string& name, const std::string& field) {
  Eigen::Isometry3d pose;
  if (const scene::ObjectPtr object = scene.FindObject(name)) {
    pose = object->pose;
  } else {
    try {
      pose = scene.FramePose(name);
    } catch (const NotFound&) {
      throw NotFound(field + ": no frame or object '" + name + "' in scene '" + scene.name() + "'");
    }
  }
  return {pose.translation().x(), pose.translation().y(),
          std::atan2(pose.linear()(1, 0), pose.linear()(0, 0))};
}

}  // namespace

ModelEntryPtr PrepareApproach(const ModelRegistry& models, const robot::RobotModel& robot,
                              const robot::Group& group, const scene::Scene& scene, const v1::PlanRequest& r,
                              planning::PlanningRequest& q) {
  if (r.goal().goal_case() == v1::PlanGoal::kTask) {
    // The task goals of this server keep the start state's base (SampleTaskSets); the approach
    // task's goal base is elsewhere, so the goal would be wrong.
    throw InvalidArgument("goal.task",
                          "planner 'approach' needs a goal with the base where it should end (a joint "
                          "state or named state of group '" +
                              group.name + "'); task goals keep the start state's base");
  }
  const int bx = robot.FindVariable("base_x_joint"), by = robot.FindVariable("base_y_joint");
  if (!HasVariable(group, bx) || !HasVariable(group, by)) {
    throw InvalidArgument("group",
                          "planner 'approach' moves the base: group '" + group.name +
                              "' has no base_x_joint and base_y_joint (use e.g. 'mobile_upper_body')");
  }
  const v1::ApproachOptions& o = r.approach();
  if (!(std::isfinite(o.base_step_m()) && o.base_step_m() >= 0 && o.base_step_m() <= kMaxStep)) {
    throw InvalidArgument("approach.base_step_m",
                          "expected ε_χ in (0, 10] m (0: 0.3), got " + std::to_string(o.base_step_m()));
  }
  const double ub = o.upper_body_step_rad();
  if (!(std::isfinite(ub) && (ub == 0 || (ub >= kMinUpperBodyStep && ub <= kMaxStep)))) {
    throw InvalidArgument(
        "approach.upper_body_step_rad",
        "expected ε_θ in [0.01, 10] rad (0: planner_params range), got " + std::to_string(ub));
  }

  // The model with the sector tree.
  const std::string& name = r.model();
  ModelEntryPtr entry;
  if (name == "none") {
    throw FailedPrecondition(
        "model: planner 'approach' follows the sector tree of a synergy model; model is 'none'");
  } else if (name.empty() || name == "auto") {
    for (const ModelEntryPtr& m : models.List()) {  // by name; a model of the task "approach" first
      if (!FitsApproach(robot, group, *m, nullptr)) continue;
      if (!entry || (m->model.task == "approach" && entry->model.task != "approach")) entry = m;
    }
    if (!entry) {
      throw FailedPrecondition(
          "model: planner 'approach' follows a sector tree; no loaded model has one over a "
          "group inside '" +
          group.name + "' (e.g. the shipped 'approach')");
    }
  } else {
    ModelRegistry::CheckName(name, "model");
    entry = models.Find(name, "model");
    std::string why;
    if (!FitsApproach(robot, group, *entry, &why)) {
      if (!entry->model.sector_tree)
        throw FailedPrecondition("model: planner 'approach' needs a sector tree; " + why);
      throw InvalidArgument("model", why);
    }
  }
  const synergy::SynergyModel& m = entry->model;
  planning::ApproachOptions& a = q.approach;
  a.sector_tree = std::make_shared<const synergy::SectorTree>(*m.sector_tree);
  a.upper_body_group = m.provenance.group_name;
  if (m.zero_order) {
    a.box = m.zero_order->box_params;
  } else {
    a.box.alpha = m.provenance.alpha;
    a.box.beta = m.provenance.beta;
  }
  a.table_pose = TableFramePose(scene, o.table_frame().empty() ? kDefaultTableFrame : o.table_frame(),
                                "approach.table_frame");
  a.base_range = o.base_step_m() > 0 ? o.base_step_m() : kDefaultBaseStep;
  a.upper_body_range = ub;  // 0: the planner's range
  return entry;
}

HandArmPlan PrepareHandArm(const ModelRegistry& models, const robot::RobotModel& robot,
                           const robot::Group& group, const v1::PlanRequest& r,
                           const std::vector<int>& goal_grasp, planning::PlanningRequest& q) {
  if (r.goal().goal_case() != v1::PlanGoal::kGrasps) {
    throw InvalidArgument("goal",
                          "planner 'hand_arm' needs a grasp set goal (goal.grasps) whose grasps give their "
                          "family");
  }
  const v1::GraspSet& set = r.goal().grasps();
  const robot::Group& hand = robot.FindGroup(set.hand() + "_hand");
  for (int v : hand.variables) {
    if (!HasVariable(group, v)) {
      throw InvalidArgument("group", "planner 'hand_arm' plans the " + set.hand() +
                                         " arm with its hand: group '" + group.name + "' lacks group '" +
                                         hand.name + "' (use '" + set.hand() + "_hand_arm')");
    }
  }
  const v1::HandArmOptions& o = r.hand_arm();
  int families = 0;
  for (int i = 0; i < set.grasps_size(); ++i) {
    const int f = set.grasps(i).family();
    const std::string field = "goal.grasps.grasps[" + std::to_string(i) + "].family";
    if (f < 1) {
      throw InvalidArgument(field,
                            "planner 'hand_arm' needs each grasp's family (>= 1), got " + std::to_string(f));
    }
    if (o.family_models_size() > 0 && f > o.family_models_size()) {
      throw InvalidArgument(field, "family " + std::to_string(f) +
                                       " has no model: hand_arm.family_models holds " +
                                       std::to_string(o.family_models_size()) + " (families 1.." +
                                       std::to_string(o.family_models_size()) + ")");
    }
    families = std::max(families, f);
  }
  if (o.family_models_size() > 0) families = o.family_models_size();

  const std::vector<std::string> hand_joints = JointNames(robot, hand);
  // One model's B_k over the hand: named (checked), "auto" (the shipped name when it fits), "none".
  auto resolve = [&](const std::string& wanted, const std::string& default_name, const std::string& field,
                     std::string* used) -> std::shared_ptr<const synergy::SynergyBox> {
    *used = "none";
    if (wanted == "none") return nullptr;
    ModelEntryPtr entry;
    if (wanted.empty() || wanted == "auto") {
      try {
        entry = models.Find(default_name, field);
      } catch (const NotFound&) {
        return nullptr;
      }
      if (entry->model.provenance.joint_names != hand_joints || !entry->box) return nullptr;
    } else {
      ModelRegistry::CheckName(wanted, field);
      entry = models.Find(wanted, field);
      if (entry->model.provenance.joint_names != hand_joints) {
        throw InvalidArgument(field, "model '" + wanted + "' was learned for group '" +
                                         entry->model.provenance.group_name + "', the grasps are of group '" +
                                         hand.name + "'");
      }
      if (!entry->box) {
        throw FailedPrecondition(field + ": model '" + wanted + "' has no zero-order synergies (no B_k)");
      }
    }
    *used = entry->name;
    return std::make_shared<const synergy::SynergyBox>(*entry->box);
  };

  HandArmPlan plan;
  planning::HandArmOptions& h = q.hand_arm;
  h.hand_group = hand.name;
  h.pregrasp_box =
      resolve(o.pregrasp_model(), kPregraspModel, "hand_arm.pregrasp_model", &plan.pregrasp_model);
  for (int f = 1; f <= families; ++f) {
    const std::string wanted = f <= o.family_models_size() ? o.family_models(f - 1) : std::string();
    std::string used;
    h.family_boxes.push_back(resolve(wanted, kFamilyModelPrefix + std::to_string(f),
                                     "hand_arm.family_models[" + std::to_string(f - 1) + "]", &used));
    plan.family_models.push_back(used);
  }
  plan.goal_grasp = goal_grasp;
  h.goal_families.clear();
  for (int g : goal_grasp) h.goal_families.push_back(set.grasps(g).family());
  return plan;
}

void FillHandArmResult(const HandArmPlan& plan, const planning::PlanningRequest& q,
                       const std::vector<Eigen::VectorXd>& path, const v1::PlanRequest& r,
                       v1::HandArmResult* out) {
  out->set_grasp_index(-1);
  out->set_pregrasp_model(plan.pregrasp_model);
  for (const std::string& m : plan.family_models) out->add_family_models(m);
  out->set_num_goal_configurations(static_cast<int>(plan.goal_grasp.size()));
  if (path.empty()) return;
  // The hand-arm planner's path ends exactly at the goal configuration it reached.
  const std::vector<Eigen::VectorXd>& goals = q.goal.configurations;
  for (std::size_t i = 0; i < goals.size() && i < plan.goal_grasp.size(); ++i) {
    if (goals[i].size() == path.back().size() && (goals[i] - path.back()).lpNorm<Eigen::Infinity>() <= 1e-9) {
      const v1::Grasp& g = r.goal().grasps().grasps(plan.goal_grasp[i]);
      out->set_grasp_index(plan.goal_grasp[i]);
      out->set_grasp_name(g.name());
      out->set_family(g.family());
      return;
    }
  }
}

}  // namespace synergos::server
