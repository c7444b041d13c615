// Planning service: a PlanRequest becomes a planning::PlanningRequest (start state, goal set in
// group configurations, synergy box of the chosen model) for core/planning's MotionPlanner, which
// races the instances on the server's one planning pool (docs/server.md, "Planning").

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <functional>
#include <memory>
#include <mutex>
#include <optional>
#include <set>
#include <thread>

#include "core/collision/collision_checker.h"
#include "core/common/error.h"
#include "core/common/log.h"
#include "core/planning/group_checker.h"
#include "core/planning/planner.h"
#include "core/tasks/task.h"
#include "core/trajectory/sampling.h"
#include "core/trajectory/trajectory.h"
#include "core/trajectory/validate.h"
#include "server/chapter5_plans.h"
#include "server/convert.h"
#include "server/goals.h"
#include "server/model_selection.h"
#include "server/services.h"
#include "server/stream_writer.h"
#include "server/task_objects.h"

namespace synergos::server {
namespace {

using Clock = std::chrono::steady_clock;
using Phase = v1::PlanEvent::Progress::Phase;

double Seconds(Clock::time_point a, Clock::time_point b) { return std::chrono::duration<double>(b - a).count(); }

// Less than this left of the call's deadline when the work starts: DEADLINE_EXCEEDED, not a plan.
constexpr double kMinimumPlanningTime = 0.005;
// Time kept back from the call's deadline for sending the response.
constexpr double kResponseReserve = 0.002;
constexpr double kDefaultAllowedTime = 5.0;
constexpr int kMaxInstances = 1024;
constexpr std::size_t kMaxGoalSolutions = 64;
constexpr double kMinimumRange = 0.01;
constexpr double kDefaultTrajectoryRate = 125.0;  // Hz: a UR CB3 controller's rate
constexpr double kMaxTrajectoryRate = 1000.0;

// Called between the phases of a plan (PlanWithProgress reports them).
using PhaseHook = std::function<void(Phase, int running_instances)>;

Eigen::VectorXd NamedStateOverHome(const robot::RobotModel& robot, const std::string& name, const std::string& field) {
  const robot::NamedState* found = nullptr;
  for (const robot::NamedState& s : robot.named_states()) {
    if (s.name == name) found = &s;
  }
  if (found == nullptr) {
    std::string known;
    for (const robot::NamedState& s : robot.named_states()) known += (known.empty() ? "" : ", ") + s.name;
    throw NotFound(field + ": no named state '" + name + "' (known: " + known + ")");
  }
  Eigen::VectorXd state = robot.HomeState();
  robot.SetGroupValues(robot.FindGroup(found->group), found->values, state);
  return state;
}

std::string Lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

// One pose goal as a flange target.
FlangeTarget PoseGoalTarget(const robot::RobotModelPtr& robot, const scene::Scene& scene, const v1::PoseGoal& g,
                            const Eigen::VectorXd& state, const std::string& field) {
  if (g.link().empty()) throw InvalidArgument(field + ".link", "required: the link whose pose is prescribed");
  if (!g.has_pose()) throw InvalidArgument(field + ".pose", "required: the wanted pose of '" + g.link() + "'");
  if (!(std::isfinite(g.position_tolerance()) && g.position_tolerance() >= 0)) {
    throw InvalidArgument(field + ".position_tolerance", "expected a finite value >= 0 in m");
  }
  if (!(std::isfinite(g.orientation_tolerance()) && g.orientation_tolerance() >= 0)) {
    throw InvalidArgument(field + ".orientation_tolerance", "expected a finite value >= 0 in rad");
  }
  const Eigen::Isometry3d pose = PoseFromProto(g.pose(), field + ".pose");
  return FlangeTargetOfLink(robot, scene, g.link(), pose, g.frame(), state, field);
}

void CheckArmInGroup(const std::vector<std::string>& arms, const std::string& side, const robot::Group& group,
                     const std::string& field) {
  if (std::find(arms.begin(), arms.end(), side) == arms.end()) {
    throw InvalidArgument(field, "the " + side + " arm is not part of group '" + group.name + "'");
  }
}

// Everything a ConstraintSet (or a goal of another kind) contributes, in group configurations.
struct SetBuilder {
  const robot::RobotModelPtr& robot;
  const robot::Group& group;
  const scene::Scene& scene;
  const Eigen::VectorXd& start;  // full state
  std::vector<std::string> arms;
  std::vector<Eigen::VectorXd> out;  // group order
  int requested = 0;                 // entries the request gave
  std::string unreachable;           // first reason an entry gave nothing
  std::vector<int> grasp_of;         // per entry of `out` from AddGrasps: its grasp's index, else -1

  void AddFull(const std::vector<Eigen::VectorXd>& states) {
    for (const Eigen::VectorXd& s : states) out.push_back(robot->GetGroupValues(group, s));
  }
  void AddTargets(const std::vector<FlangeTarget>& targets, const std::string& field) {
    for (const FlangeTarget& t : targets) CheckArmInGroup(arms, t.side, group, field);
    std::string reason;
    const std::vector<Eigen::VectorXd> solved = SolveFlangeTargets(robot, targets, start, kMaxGoalSolutions, &reason);
    if (solved.empty() && unreachable.empty()) unreachable = field + ": " + reason;
    AddFull(solved);
  }
  void AddPoses(const google::protobuf::RepeatedPtrField<v1::PoseGoal>& goals, const std::string& field, bool together) {
    if (together) {
      if (goals.size() > 2) throw InvalidArgument(field, "expected one pose goal per hand, at most 2, got " + std::to_string(goals.size()));
      std::vector<FlangeTarget> targets;
      for (int i = 0; i < goals.size(); ++i) {
        targets.push_back(PoseGoalTarget(robot, scene, goals[i], start, field + "[" + std::to_string(i) + "]"));
        if (i == 1 && targets[0].side == targets[1].side) {
          throw InvalidArgument(field + "[1].link", "both pose goals are for the " + targets[0].side + " arm");
        }
      }
      ++requested;
      AddTargets(targets, field);
      return;
    }
    for (int i = 0; i < goals.size(); ++i) {
      const std::string f = field + "[" + std::to_string(i) + "]";
      ++requested;
      AddTargets({PoseGoalTarget(robot, scene, goals[i], start, f)}, f);
    }
  }
  void AddGrasps(const v1::GraspSet& set, const std::vector<Eigen::Isometry3d>& object_poses, const std::string& field) {
    if (set.object().empty()) throw InvalidArgument(field + ".object", "required: the scene object to grasp");
    const scene::ObjectPtr object = scene.FindObject(set.object());
    if (!object) throw NotFound(field + ".object: no object '" + set.object() + "' in scene '" + scene.name() + "'");
    if (set.hand() != "left" && set.hand() != "right") {
      throw InvalidArgument(field + ".hand", "expected 'left' or 'right', got '" + set.hand() + "'");
    }
    CheckArmInGroup(arms, set.hand(), group, field + ".hand");
    if (set.grasps_size() == 0) throw InvalidArgument(field + ".grasps", "empty goal set: expected at least one grasp");
    std::vector<int> order(static_cast<std::size_t>(set.grasps_size()));
    for (int i = 0; i < set.grasps_size(); ++i) order[static_cast<std::size_t>(i)] = i;
    std::stable_sort(order.begin(), order.end(),
                     [&](int a, int b) { return set.grasps(a).quality() > set.grasps(b).quality(); });
    std::vector<Eigen::Isometry3d> poses = {object->pose};
    poses.insert(poses.end(), object_poses.begin(), object_poses.end());
    const robot::Group& hand = robot->FindGroup(set.hand() + "_hand");
    for (int i : order) {
      const v1::Grasp& g = set.grasps(i);
      const std::string f = field + ".grasps[" + std::to_string(i) + "]";
      if (!(std::isfinite(g.quality()) && g.quality() >= 0)) throw InvalidArgument(f + ".quality", "expected a finite value >= 0");
      const Eigen::Isometry3d palm_in_object = OptionalPose(g.has_palm_in_object(), g.palm_in_object(), f + ".palm_in_object");
      for (const Eigen::Isometry3d& object_pose : poses) {
        ++requested;
        const FlangeTarget t = FlangeTargetOfLink(robot, scene, set.hand() + "_palm_link", object_pose * palm_in_object,
                                                  "world", start, f);
        std::string reason;
        std::vector<Eigen::VectorXd> solved = SolveFlangeTargets(robot, {t}, start, kMaxGoalSolutions, &reason);
        if (solved.empty() && unreachable.empty()) unreachable = f + ": " + reason;
        for (Eigen::VectorXd& s : solved) {
          if (g.hand().positions_size() > 0 || g.hand().names_size() > 0) {
            s = GroupStateFromProto(*robot, hand, g.hand(), f + ".hand", s);
          }
        }
        AddFull(solved);
        grasp_of.resize(out.size() - solved.size(), -1);
        grasp_of.resize(out.size(), i);
      }
    }
  }
  void AddConstraintSet(const v1::ConstraintSet& set, const std::string& field) {
    for (int i = 0; i < set.configurations_size(); ++i) {
      ++requested;
      const std::string f = field + ".configurations[" + std::to_string(i) + "]";
      out.push_back(robot->GetGroupValues(group, GroupStateFromProto(*robot, group, set.configurations(i), f, start)));
    }
    AddPoses(set.poses(), field + ".poses", false);
    std::vector<Eigen::Isometry3d> object_poses;
    for (int i = 0; i < set.object_poses_size(); ++i) {
      object_poses.push_back(PoseFromProto(set.object_poses(i), field + ".object_poses[" + std::to_string(i) + "]"));
    }
    if (!object_poses.empty() && set.grasps_size() == 0) {
      throw InvalidArgument(field + ".object_poses", "object poses need grasps to try at them");
    }
    for (int i = 0; i < set.grasps_size(); ++i) {
      AddGrasps(set.grasps(i), object_poses, field + ".grasps[" + std::to_string(i) + "]");
    }
  }
};

// What a request is turned into before the core runs.
struct PreparedPlan {
  planning::PlanningRequest request;
  ModelEntryPtr model;  // null: no synergies
  std::vector<RankedModel> choices;
  SceneVersionPtr scene;
  collision::CollisionWorldPtr world;  // the scene version's, or one under the request's padding
  std::shared_ptr<collision::AllowedCollisions> allowed;  // null: every contact counts
  std::vector<CarriedObject> carried;  // a task goal's carried objects, attached in `world`
  std::string empty_goal_reason;  // set: the goal set is empty, the answer is UNREACHABLE
  std::optional<HandArmPlan> hand_arm;  // planner "hand_arm": what the result reports
  double prepare_seconds = 0.0;
  // Time parameterisation of the path (TOTG), when wanted.
  bool time_parameterise = true;
  trajectory::TimeParameterizationParams timing;
  double trajectory_rate_hz = kDefaultTrajectoryRate;
};

// The collision bodies of one hand: its finger links (moved by the hand group) and its palm.
std::vector<int> HandBodies(const collision::CollisionWorld& world, const std::string& side) {
  std::vector<int> bodies = world.BodiesMovedBy(side + "_hand");
  const std::vector<robot::Link>& links = world.robot().links();
  for (std::size_t i = 0; i < links.size(); ++i) {
    if (links[i].name != side + "_palm_link") continue;
    const int body = world.LinkBody(static_cast<int>(i));
    if (body >= 0 && std::find(bodies.begin(), bodies.end(), body) == bodies.end()) bodies.push_back(body);
  }
  return bodies;
}

collision::CollisionParams PaddingFromProto(const v1::Padding& padding, const std::string& field) {
  collision::CollisionParams p;
  p.planning_margin = FiniteValue(padding.planning_margin(), field + ".planning_margin");
  p.validation_margin = FiniteValue(padding.validation_margin(), field + ".validation_margin");
  if (!(p.planning_margin >= 0.0 && p.planning_margin <= 0.5)) {
    throw InvalidArgument(field + ".planning_margin",
                          "expected metres in [0, 0.5], got " + std::to_string(p.planning_margin));
  }
  if (!(p.validation_margin >= 0.0 && p.validation_margin <= p.planning_margin)) {
    throw InvalidArgument(field + ".validation_margin",
                          "expected metres in [0, planning_margin = " + std::to_string(p.planning_margin) +
                              "], got " + std::to_string(p.validation_margin));
  }
  return p;
}

PreparedPlan Prepare(ServerState& state, const Call& call, const v1::PlanRequest& r) {
  const Clock::time_point t0 = Clock::now();
  PreparedPlan p;
  const RobotEntry& entry = state.Robot(r.robot());
  const robot::RobotModelPtr& model = entry.model;
  const robot::RobotModel& robot = *model;
  if (r.group().empty()) throw InvalidArgument("group", "required: the planning group (e.g. 'arms', 'left_arm')");
  const robot::Group& group = FindGroup(robot, r.group(), "group");
  const Eigen::VectorXd base = r.start_named_state().empty()
                                   ? robot.HomeState()
                                   : NamedStateOverHome(robot, r.start_named_state(), "start_named_state");
  const Eigen::VectorXd start = GroupStateFromProto(robot, group, r.start_state(), "start_state", base);

  p.scene = entry.scenes->Current();
  if (r.expected_scene_version() != 0 && r.expected_scene_version() != p.scene->version()) {
    throw FailedPrecondition("expected_scene_version: the request expects version " +
                             std::to_string(r.expected_scene_version()) + ", the current version is " +
                             std::to_string(p.scene->version()));
  }
  // This plan's padding, carried objects and allowed contacts; the scene version itself is not
  // changed.
  const collision::CollisionParams padding =
      r.has_padding() ? PaddingFromProto(r.padding(), "padding") : p.scene->padding();
  std::optional<tasks::Task> task;
  TaskObjects task_objects;
  if (r.goal().goal_case() == v1::PlanGoal::kTask) {
    // A task goal plans in the scene with the objects its hands carry attached (docs/server.md,
    // "Task goals"): a world derived from the version, shared by the calls of the same task.
    const v1::TaskGoal& tg = r.goal().task();
    if (tg.task().empty()) throw InvalidArgument("goal.task.task", "required: a task name");
    task = LoadNamedTask(state.robots_dir, robot.name(), tg.task(), "goal.task.task");
    if (!tg.parameters().empty()) {
      throw InvalidArgument("goal.task.parameters",
                            "task '" + tg.task() +
                                "' is sampled over its own parameter "
                                "ranges; fixing parameters is not supported by this server version");
    }
    const std::map<std::string, std::string> bindings(tg.scene_objects().begin(), tg.scene_objects().end());
    task_objects = PlanTaskObjects(robot, *task, *p.scene->scene(), bindings, "goal.task");
    p.carried = task_objects.carried;
  }
  if (!task_objects.changes.empty()) {
    p.world = p.scene->DerivedWorld(task_objects.key, padding,
                                    [&](const scene::Scene& s) { return s.Apply(task_objects.changes); });
  } else {
    p.world = r.has_padding() ? p.scene->WorldWithPadding(padding) : p.scene->World();
  }
  auto allowed = [&p]() -> collision::AllowedCollisions& {
    if (!p.allowed) p.allowed = std::make_shared<collision::AllowedCollisions>(*p.world);
    return *p.allowed;
  };
  for (int i = 0; i < r.allowed_collisions_size(); ++i) {
    const v1::AllowedCollision& a = r.allowed_collisions(i);
    const std::string field = "allowed_collisions[" + std::to_string(i) + "]";
    if (a.a().empty()) throw InvalidArgument(field + ".a", "required: a link or object name");
    if (a.b().empty()) throw InvalidArgument(field + ".b", "required: a link or object name, or \"*\"");
    try {
      allowed().Allow(a.a(), a.b());
    } catch (const NotFound& e) {
      throw NotFound(field + ": " + e.what());
    }
  }
  for (const auto& [name, f] : {std::pair<const char*, double>{"velocity_scaling", r.velocity_scaling()},
                                 std::pair<const char*, double>{"acceleration_scaling", r.acceleration_scaling()}}) {
    if (!(std::isfinite(f) && f >= 0 && f <= 1)) throw InvalidArgument(name, "expected a value in [0, 1] (0: 1)");
  }
  p.time_parameterise = r.has_time_parameterise() ? r.time_parameterise() : true;
  if (r.velocity_scaling() > 0) p.timing.velocity_scaling = r.velocity_scaling();
  if (r.acceleration_scaling() > 0) p.timing.acceleration_scaling = r.acceleration_scaling();
  if (!(std::isfinite(r.trajectory_rate_hz()) && r.trajectory_rate_hz() >= 0 &&
        r.trajectory_rate_hz() <= kMaxTrajectoryRate)) {
    throw InvalidArgument("trajectory_rate_hz",
                          "expected a rate in [0, " + std::to_string(kMaxTrajectoryRate) +
                              "] Hz (0: 125), got " + std::to_string(r.trajectory_rate_hz()));
  }
  if (r.trajectory_rate_hz() > 0) p.trajectory_rate_hz = r.trajectory_rate_hz();
  if (!(std::isfinite(r.allowed_time_s()) && r.allowed_time_s() >= 0)) {
    throw InvalidArgument("allowed_time_s", "expected a finite time >= 0 in s (0: the default), got " +
                                                std::to_string(r.allowed_time_s()));
  }
  if (r.num_instances() < 0 || r.num_instances() > kMaxInstances) {
    throw InvalidArgument("num_instances", "expected 0 (one per planning thread) to " + std::to_string(kMaxInstances) +
                                               ", got " + std::to_string(r.num_instances()));
  }

  planning::PlanningRequest& q = p.request;
  q.group = group.name;
  q.start_state = start;
  q.deterministic = r.deterministic();
  if (r.seed() != 0) q.seed = r.seed();
  q.params.instances = r.num_instances() > 0 ? r.num_instances() : static_cast<int>(state.planning_pool->size());
  for (const auto& [key, value] : r.planner_params()) {
    const std::string field = "planner_params[" + key + "]";
    const double v = ParseNumber(value, field);
    if (key == "range") {
      // OMPL's RRTConnect extends in a loop that polls no termination condition: a tiny range
      // would keep a thread busy long after the call's deadline or cancellation.
      if (v != 0 && v < kMinimumRange) {
        throw InvalidArgument(field, "expected 0 (the planner's rule) or a range >= " + std::to_string(kMinimumRange) +
                                         " rad, got " + value);
      }
      q.params.range = v;
    } else if (key == "max_iterations") {
      if (v < 0 || v > 1e9 || v != std::floor(v)) throw InvalidArgument(field, "expected an integer in [0, 1e9]");
      q.params.max_iterations = static_cast<int>(v);
    } else if (key == "motion_resolution_rad") {
      if (!(v > 0)) throw InvalidArgument(field, "expected a resolution > 0 in rad");
      q.params.motion_resolution_rad = v;
    } else if (key == "cost_target") {
      if (v < 0) throw InvalidArgument(field, "expected a cost >= 0");
      q.params.cost_target = v;
    } else {
      throw InvalidArgument(field, "unknown parameter; expected range, max_iterations, motion_resolution_rad or "
                                   "cost_target");
    }
  }

  // ---- the goal set (and the start set of the query procedure) ----
  SetBuilder goal{model, group, *p.scene->scene(), start, GroupArms(robot, group), {}, 0, {}, {}};
  SetBuilder start_set{model, group, *p.scene->scene(), start, goal.arms, {}, 0, {}, {}};
  std::string task_name;
  const v1::PlanGoal& g = r.goal();
  switch (g.goal_case()) {
    case v1::PlanGoal::GOAL_NOT_SET:
      throw InvalidArgument("goal", "required: a joint state, named state, pose goals, grasps, query sets or a task");
    case v1::PlanGoal::kJointState:
      goal.out.push_back(robot.GetGroupValues(group, GroupStateFromProto(robot, group, g.joint_state(), "goal.joint_state", start)));
      break;
    case v1::PlanGoal::kNamedState:
      goal.out.push_back(robot.GetGroupValues(group, NamedStateOverHome(robot, g.named_state(), "goal.named_state")));
      break;
    case v1::PlanGoal::kPose:
      if (g.pose().goals_size() == 0) throw InvalidArgument("goal.pose.goals", "empty goal set: expected one or two pose goals");
      goal.AddPoses(g.pose().goals(), "goal.pose.goals", true);
      break;
    case v1::PlanGoal::kGrasps:
      goal.AddGrasps(g.grasps(), {}, "goal.grasps");
      break;
    case v1::PlanGoal::kQueries: {
      const v1::QueryProcedure& qp = g.queries();
      if (qp.num_sampled_queries() < 0) throw InvalidArgument("goal.queries.num_sampled_queries", "expected N_c >= 0 (0: 100)");
      if (qp.num_sampled_queries() > 0) q.params.query.num_sampled_queries = qp.num_sampled_queries();
      if (!(std::isfinite(qp.max_box_distance()) && qp.max_box_distance() >= 0)) {
        throw InvalidArgument("goal.queries.max_box_distance", "expected a finite distance >= 0 in rad (0: unlimited)");
      }
      if (qp.max_box_distance() > 0) q.params.query.max_box_distance = qp.max_box_distance();
      start_set.AddConstraintSet(qp.start_set(), "goal.queries.start_set");
      goal.AddConstraintSet(qp.goal_set(), "goal.queries.goal_set");
      if (goal.requested == 0) {
        throw InvalidArgument("goal.queries.goal_set", "empty goal set: expected configurations, poses or grasps");
      }
      if (start_set.requested > 0 && start_set.out.empty()) {
        p.empty_goal_reason = "start set: no configuration reaches it (" + start_set.unreachable + ")";
      }
      break;
    }
    case v1::PlanGoal::kTask: {
      task_name = g.task().task();
      // A hand reaching for an object (a grasp in the goal set only) may touch it; the carried
      // objects' contacts with their hands are allowed by the attachment.
      for (const auto& [side, object] : task_objects.targets) {
        for (int body : HandBodies(*p.world, side)) allowed().Allow(p.world->body(body).name, object);
      }
      // A named model with B_k for this group: each draw takes the collision-free IK branch combination
      // nearest to the model's mean, the human-like branch of its demonstrations, as the thesis's
      // Table 4.2 queries do (docs/server.md). Otherwise the combination nearest to the start, which
      // the query procedure then checks.
      Eigen::VectorXd reference;
      std::unique_ptr<planning::GroupChecker> task_checker;
      std::function<bool(const Eigen::VectorXd&)> accept;
      const std::string& named = r.model();
      if (!named.empty() && named != "auto" && named != "none") {
        ModelRegistry::CheckName(named, "model");
        const auto entry = state.models->Find(named, "model");
        if (entry->box && entry->box->mean().size() == static_cast<Eigen::Index>(group.variables.size())) {
          reference = start;
          robot.SetGroupValues(group, entry->box->mean(), reference);
          task_checker = std::make_unique<planning::GroupChecker>(p.world, group.name, start,
                                                                  q.params.motion_resolution_rad, &allowed());
          accept = [&](const Eigen::VectorXd& full) { return task_checker->IsValid(robot.GetGroupValues(group, full)); };
        }
      }
      const TaskSets sets =
          SampleTaskSets(model, group, *task, start, q.params.query.num_sampled_queries,
                         r.seed() != 0 ? r.seed() : 1, accept ? &reference : nullptr, accept);
      start_set.out = sets.start;
      goal.out = sets.goal;
      goal.requested = sets.draws;
      goal.unreachable = sets.first_reason;
      if (sets.start.empty()) p.empty_goal_reason = "task '" + task_name + "': no start configuration reachable (" + sets.first_reason + ")";
      break;
    }
  }
  call.CheckStop();
  if (goal.out.empty() && p.empty_goal_reason.empty()) {
    p.empty_goal_reason = "no goal configuration reachable (" + goal.unreachable + ")";
  }
  q.goal = planning::ConfigurationSet::List(goal.out);
  if (!start_set.out.empty()) q.start_set = planning::ConfigurationSet::List(start_set.out);

  // ---- the synergy model ----
  const std::string planner = Lower(r.planner());
  const std::string model_name = r.model();
  const bool approach = planner == planning::kApproach;
  if (approach) {
    // The sector tree's model spans the upper body, not the planning group: no B_k of the group.
    p.model = PrepareApproach(*state.models, robot, group, *p.scene->scene(), r, q);
  } else if (model_name == "none") {
    // no synergies
  } else if (model_name.empty() || model_name == "auto") {
    std::vector<Eigen::VectorXd> samples = start_set.out.empty()
                                               ? std::vector<Eigen::VectorXd>{robot.GetGroupValues(group, start)}
                                               : start_set.out;
    samples.insert(samples.end(), goal.out.begin(), goal.out.end());
    if (samples.size() >= 2) {
      const synergy::SynergyBasis basis = SampleBasis(robot, group, samples, "goal");
      p.choices = RankModels(*state.models, robot, group, basis, samples, task_name, {}, "model");
      if (!p.choices.empty()) p.model = p.choices.front().entry;
    }
  } else {
    ModelRegistry::CheckName(model_name, "model");
    p.model = state.models->Find(model_name, "model");
    std::vector<std::string> joints;
    for (int v : group.variables) joints.push_back(robot.variables()[static_cast<std::size_t>(v)].name);
    if (p.model->model.provenance.joint_names != joints) {
      throw InvalidArgument("model", "model '" + model_name + "' was learned for group '" +
                                         p.model->model.provenance.group_name + "', the request plans group '" +
                                         group.name + "'");
    }
  }
  if (p.model && p.model->box && !approach)
    q.box = std::make_shared<const synergy::SynergyBox>(*p.model->box);
  // Post-processing: core/planning's shortcutting, keeping the path in B_k when there is a box.
  q.shortcut.enabled = r.has_simplify() ? r.simplify() : true;
  q.params.try_direct_motion = r.has_try_direct_motion() ? r.try_direct_motion() : true;
  q.shortcut.keep_in_box = q.shortcut.enabled && q.box != nullptr;
  if (planner.empty() || planner == "auto") {
    q.planner = p.model && p.model->box && p.model->box->dimension() >= 1 ? planning::kZosRrtConnect
                                                                          : planning::kRrtConnect;
  } else if (planning::IsPlannerId(planner)) {
    q.planner = planner;
  } else {
    throw NotFound("planner: unknown planner '" + r.planner() + "'; expected one of " +
                   planning::PlannerIdList() + " (or \"auto\")");
  }
  if (p.model && !p.model->box && !planning::NeedsSynergyTree(q.planner) && !approach) {
    throw InvalidArgument("model", "model '" + p.model->name + "' has no zero-order synergies (no B_k)");
  }
  if (planning::NeedsSynergyTree(q.planner)) {
    // The first-order planners follow the model's synergy tree (Section 4.4.1).
    if (!p.model || !p.model->tree) {
      throw FailedPrecondition(
          "model: planner '" + q.planner + "' follows a synergy tree and needs a model of group '" +
          group.name + "' that has one; " +
          (!p.model
               ? std::string(model_name == "none" ? "model is 'none'" : "no model of the group is loaded")
               : "model '" + p.model->name + "' has none"));
    }
    q.synergy_tree = p.model->tree;
  }
  if (p.allowed) q.allowed_collisions = p.allowed;
  if (q.planner == planning::kHandArm)
    p.hand_arm = PrepareHandArm(*state.models, robot, group, r, goal.grasp_of, q);
  if (q.planner == planning::kZosRrtConnect && !p.model) {
    throw FailedPrecondition("model: planner 'zos_rrtconnect' plans in B_k and needs a synergy model of group '" +
                             group.name + "'; " +
                             (model_name == "none" ? std::string("model is 'none'")
                                                   : "no model of the group is loaded (use planner 'rrtconnect')"));
  }
  p.prepare_seconds = Seconds(t0, Clock::now());
  return p;
}

void FillResult(const robot::RobotModel& robot, const PreparedPlan& p, const v1::PlanRequest& request,
                const planning::PlanningResult& res, double total_seconds, v1::PlanResult* out) {
  const robot::Group& group = robot.FindGroup(p.request.group);
  auto* status = out->mutable_status();
  switch (res.status) {
    case planning::PlanningStatus::kSolved:
      status->set_code(v1::Status::SUCCESS);
      break;
    case planning::PlanningStatus::kTimeout:
    case planning::PlanningStatus::kNotSolved:
      status->set_code(v1::Status::NO_SOLUTION_IN_TIME);
      break;
    case planning::PlanningStatus::kCancelled:
      status->set_code(v1::Status::STOPPED);
      break;
    case planning::PlanningStatus::kInvalidStart:
    case planning::PlanningStatus::kInvalidGoal:
    case planning::PlanningStatus::kNoValidQuery:
      status->set_code(v1::Status::UNREACHABLE);
      break;
  }
  if (res.status != planning::PlanningStatus::kSolved) {
    status->set_reason(std::string(planning::ToString(res.status)) + ": " + res.message);
  }
  auto* traj = out->mutable_trajectory();
  for (const std::string& n : GroupJointNames(robot, group)) traj->add_joint_names(n);
  for (const Eigen::VectorXd& q : res.path) {
    auto* pt = traj->add_points();
    for (Eigen::Index i = 0; i < q.size(); ++i) pt->add_positions(q[i]);
  }
  auto* m = out->mutable_metrics();
  m->set_path_length(res.path.empty() ? 0.0 : res.metrics.joint_motion_rad);
  m->set_planning_time_s(total_seconds);
  m->set_query_selection_time_s(p.prepare_seconds + res.query_seconds);
  m->set_solve_time_s(res.winning_instance >= 0
                          ? res.instances[static_cast<std::size_t>(res.winning_instance)].search_seconds
                          : res.search_seconds);
  m->set_iterations(res.iterations);
  m->set_tree_nodes(res.tree_nodes);
  m->set_collision_checks(res.collision_checks);
  m->set_valid_motion_rate(res.valid_motion_rate);
  m->set_fraction_in_box(res.path.empty() ? -1.0 : res.metrics.fraction_in_box);
  m->set_human_likeness(-1.0);
  m->set_upstream(-1.0);
  m->set_cost(res.cost > 0 ? res.cost : 0.0);
  m->set_num_queries(std::min<int>(p.request.params.instances, std::max(0, res.num_valid_queries)));
  m->set_num_valid_queries(res.num_valid_queries);
  out->set_scene_version(p.scene->version());
  if (p.model) {
    out->set_model(p.model->name);
    out->set_model_revision(p.model->revision);
    out->set_model_sha256(p.model->sha256);
  } else {
    out->set_model("none");
  }
  out->set_seed(res.seed);
  out->set_winning_instance(res.winning_instance);
  out->set_direct_motion(res.direct_motion);
  out->set_planner(p.request.planner);
  if (p.hand_arm) FillHandArmResult(*p.hand_arm, p.request, res.path, request, out->mutable_hand_arm());
  for (const CarriedObject& c : p.carried) {
    v1::CarriedObject* co = out->add_carried_objects();
    co->set_object(c.object);
    co->set_scene_object(c.scene_object);
    co->set_geometry_source(c.geometry_source);
    co->set_hand(c.hand);
    co->set_grasp(c.grasp);
    v1::AttachedObject* a = co->mutable_attached();
    ObjectToProto(*c.attached->object, false, a->mutable_object());
    a->set_link(c.attached->link);
    for (const std::string& t : c.attached->touch_links) a->add_touch_links(t);
  }
  for (const RankedModel& c : p.choices) {
    auto* mc = out->add_model_choices();
    mc->set_model(c.entry->name);
    mc->set_likeness(c.likeness);
  }
}

// The path timed with core/trajectory's time-optimal profile (TOTG) under the group's velocity and
// acceleration limits times the request's scaling, sampled at the request's rate, and passed through
// the validation gate (limits, rest at the end, start at the path's start, dense collision re-check
// at the validation margin with the plan's allowed contacts) before it goes into the response. A
// refusal of the gate (the dense re-check can find a contact between the states the planner checked,
// e.g. under a zero padding) is returned: the gate's report, and no timed trajectory.
std::string TimeParameterise(const robot::RobotModel& robot, const PreparedPlan& p,
                      const std::vector<Eigen::VectorXd>& path, v1::PlanResult* out) {
  const Clock::time_point t0 = Clock::now();
  const std::vector<trajectory::TrajectoryJoint> joints = trajectory::JointsOfGroup(robot, p.request.group);
  trajectory::Trajectory timed;
  trajectory::SampledTrajectory sampled;
  try {
    timed = trajectory::Parameterize(path, joints, p.timing);
    sampled = trajectory::Sample(timed, p.trajectory_rate_hz);
  } catch (const InvalidArgument& e) {
    // The request's values were checked before planning: what is left is the server's own doing.
    throw std::runtime_error(std::string("time parameterisation of the planned path failed: ") + e.what());
  }
  trajectory::CollisionRecheck recheck;
  recheck.world = p.world;
  recheck.full_state = p.request.start_state;
  recheck.allowed = p.allowed.get();
  const trajectory::ValidationReport report =
      trajectory::ValidateTrajectory(sampled, joints, path.front(), {}, &recheck);
  out->mutable_metrics()->set_time_parameterisation_s(Seconds(t0, Clock::now()));
  if (!report.ok()) return "the time-parameterised path failed the validation gate: " + report.Summary();
  auto* traj = out->mutable_timed_trajectory();
  for (const std::string& n : sampled.joint_names) traj->add_joint_names(n);
  for (const trajectory::TrajectoryPoint& point : sampled.points) {
    auto* pt = traj->add_points();
    pt->set_time_from_start_s(point.time);
    for (Eigen::Index i = 0; i < point.position.size(); ++i) pt->add_positions(point.position[i]);
    for (Eigen::Index i = 0; i < point.velocity.size(); ++i) pt->add_velocities(point.velocity[i]);
  }
  out->set_trajectory_duration_s(timed.duration());
  out->set_trajectory_rate_hz(p.trajectory_rate_hz);
  return {};
}

// The whole plan of one call, on a scheduler worker. `hook` (may be empty) hears the phases.
void RunPlan(ServerState& state, Call& call, const v1::PlanRequest& r, v1::PlanResult* out, const PhaseHook& hook) {
  const Clock::time_point t0 = Clock::now();
  const double remaining = call.token.has_deadline() ? Seconds(Clock::now(), call.token.deadline()) : 1e6;
  if (remaining < kMinimumPlanningTime) {
    throw CallError(grpc::StatusCode::DEADLINE_EXCEEDED,
                    "deadline: " + std::to_string(std::max(0.0, remaining) * 1e3) + " ms left when planning could start; "
                    "a plan needs at least " + std::to_string(kMinimumPlanningTime * 1e3) + " ms");
  }
  if (hook) hook(v1::PlanEvent::Progress::SELECTING_QUERIES, 0);
  PreparedPlan p = Prepare(state, call, r);
  const robot::RobotModel& robot = *state.Robot(r.robot()).model;
  if (!p.empty_goal_reason.empty()) {
    planning::PlanningResult none;
    none.status = planning::PlanningStatus::kInvalidGoal;
    none.message = p.empty_goal_reason;
    none.seed = p.request.seed.value_or(0);
    FillResult(robot, p, r, none, Seconds(t0, Clock::now()), out);
    return;
  }
  const double left = call.token.has_deadline() ? Seconds(Clock::now(), call.token.deadline()) - kResponseReserve : 1e6;
  if (left <= 0) call.CheckStop();
  const double wanted = r.allowed_time_s() > 0 ? r.allowed_time_s() : kDefaultAllowedTime;
  p.request.allowed_time = std::max(1e-3, std::min(wanted, left));
  if (hook) hook(v1::PlanEvent::Progress::PLANNING, p.request.params.instances);
  planning::MotionPlanner planner(p.world, *state.planning_pool);
  planning::PlanningResult res;
  try {
    res = planner.Plan(p.request, &call.token);
  } catch (const InvalidArgument& e) {
    if (e.field() == "planner") {
      throw NotFound("planner: unknown planner '" + r.planner() + "'; " + e.what() + " (or \"auto\")");
    }
    throw;
  }
  if (res.status == planning::PlanningStatus::kInvalidStart &&
      res.message.rfind("start_state in collision", 0) == 0) {
    throw FailedPrecondition(res.message);
  }
  if (res.status == planning::PlanningStatus::kCancelled) call.CheckStop();
  std::string refused;
  if (res.status == planning::PlanningStatus::kSolved && p.time_parameterise) {
    if (hook) hook(v1::PlanEvent::Progress::TIME_PARAMETERISING, 0);
    refused = TimeParameterise(robot, p, res.path, out);
  }
  FillResult(robot, p, r, res, Seconds(t0, Clock::now()), out);
  if (!refused.empty()) {
    out->mutable_status()->set_code(v1::Status::INVALID_PATH);
    out->mutable_status()->set_reason(refused);
  }
}

// ------------------------------------------------------------------- PlanWithProgress

class PlanStream;

// One thread for every streaming plan: every 100 ms it sends each running stream a progress event.
class ProgressTicker {
 public:
  ProgressTicker() : thread_([this] { Loop(); }) {}
  ~ProgressTicker() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stopping_ = true;
    }
    wake_.notify_all();
    thread_.join();
  }
  void Add(PlanStream* s) {
    std::lock_guard<std::mutex> lock(mutex_);
    streams_.insert(s);
  }
  void Remove(PlanStream* s) {
    std::lock_guard<std::mutex> lock(mutex_);
    streams_.erase(s);
  }

 private:
  void Loop();
  std::mutex mutex_;
  std::condition_variable wake_;
  std::set<PlanStream*> streams_;
  bool stopping_ = false;
  std::thread thread_;
};

ProgressTicker& Ticker() {
  // Joined at exit; streams remove themselves before they finish.
  static ProgressTicker ticker;
  return ticker;
}

class PlanStream final : public grpc::ServerWriteReactor<v1::PlanEvent> {
 public:
  Call call;

  void OnCancel() override { call.token.Cancel(); }
  void OnDone() override { Release(); }
  /// The stream is deleted when gRPC is done with it and the handler that made it let go.
  void Release() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }
  void OnWriteDone(bool ok) override { writer_.OnWriteDone(ok); }

  void SetPhase(Phase phase, int running) {
    phase_ = phase;
    running_ = running;
    SendProgress();
  }
  Phase phase() const { return phase_.load(); }
  void SendProgress() {
    v1::PlanEvent e;
    auto* p = e.mutable_progress();
    p->set_phase(phase_.load());
    p->set_elapsed_s(std::chrono::duration<double>(Clock::now() - call.received).count());
    p->set_running_instances(running_.load());
    Push(std::move(e));
  }
  /// The last act on this stream: the result event (status OK) and Finish.
  void End(const grpc::Status& status, v1::PlanEvent* result) {
    Ticker().Remove(this);
    const bool with_result = status.ok() && result != nullptr;
    if (with_result) FillHeader(*result);
    writer_.End(status, with_result ? result : nullptr);
  }

 private:
  void FillHeader(v1::PlanEvent& e) {
    e.mutable_header()->set_request_id(call.request_id);
    e.mutable_header()->set_server_version(SYNERGOS_VERSION);
    e.mutable_header()->set_server_time_s(std::chrono::duration<double>(Clock::now() - call.received).count());
  }
  void Push(v1::PlanEvent e) {
    FillHeader(e);
    // One progress event waiting is enough: a newer one replaces it.
    writer_.Push(std::move(e), [](const v1::PlanEvent& waiting) { return waiting.has_progress(); });
  }

  StreamWriter<PlanStream, v1::PlanEvent> writer_{this};
  std::atomic<Phase> phase_{v1::PlanEvent::Progress::QUEUED};
  std::atomic<int> running_{0};
  std::atomic<int> refs_{2};
};

void ProgressTicker::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  while (!stopping_) {
    wake_.wait_for(lock, std::chrono::milliseconds(100));
    if (stopping_) break;
    for (PlanStream* s : streams_) s->SendProgress();
  }
}

}  // namespace

grpc::ServerUnaryReactor* PlanningService::Plan(grpc::CallbackServerContext* ctx, const v1::PlanRequest* req,
                                                v1::PlanResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Planning.Plan", req, resp,
                    [this](Call& call, const v1::PlanRequest& r, v1::PlanResponse& out) {
                      RunPlan(state_, call, r, out.mutable_result(), {});
                    });
}

grpc::ServerWriteReactor<v1::PlanEvent>* PlanningService::PlanWithProgress(grpc::CallbackServerContext* ctx,
                                                                          const v1::PlanRequest* req) {
  auto* stream = new PlanStream();
  stream->call.method = "Planning.PlanWithProgress";
  const grpc::Status admitted = AdmitCall(state_.runtime, ctx, req->header(), stream->call);
  if (!admitted.ok()) {
    stream->End(admitted, nullptr);
    stream->Release();
    return stream;
  }
  Ticker().Add(stream);
  const bool queued = state_.runtime.scheduler->TrySubmit([this, stream, req] {
    v1::PlanEvent result;
    const grpc::Status status = RunCall(stream->call, result.mutable_header(), [&](Call& call) {
      RunPlan(state_, call, *req, result.mutable_result(),
              [stream](Phase phase, int running) { stream->SetPhase(phase, running); });
    });
    stream->End(status, &result);
  });
  if (!queued) {
    stream->End(QueueRefusal(state_.runtime, stream->call), nullptr);
  } else if (stream->phase() == v1::PlanEvent::Progress::QUEUED) {
    stream->SendProgress();
  }
  stream->Release();
  return stream;
}

}  // namespace synergos::server
