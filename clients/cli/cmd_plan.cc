// `synergos plan`: Planning.PlanWithProgress (a live progress line) or Planning.Plan (--unary).
#include <unistd.h>

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/request_file.h"
#include "cli/values.h"

namespace synergos::cli {
namespace {

struct PlanArgs {
  std::string request_file;
  std::string group;
  std::string start;
  std::string goal;
  std::vector<std::string> goal_poses;
  std::string goal_frame;
  double position_tolerance = 0.0;
  double orientation_tolerance = 0.0;
  std::string task;
  std::vector<std::string> task_params;
  std::vector<std::string> task_objects;
  std::string planner;
  std::vector<std::string> planner_params;
  std::string model;
  double time = -1.0;
  int instances = -1;
  uint64_t seed = 0;
  bool seed_given = false;
  bool deterministic = false;
  bool no_simplify = false;
  std::vector<std::string> allow;
  uint64_t expected_scene_version = 0;
  double velocity_scaling = 0.0;
  double acceleration_scaling = 0.0;
  std::string padding;
  bool no_timing = false;
  bool no_direct = false;
  double rate_hz = 0.0;
  bool unary = false;
  bool print_path = false;
  bool print_trajectory = false;
  std::string save;
  // Planner "approach" (PlanRequest.approach) and "hand_arm" (PlanRequest.hand_arm).
  std::string table_frame;
  double base_step = 0.0;
  double upper_body_step = 0.0;
  std::string pregrasp_model;
  std::vector<std::string> family_models;
};

v1::PlanRequest BuildRequest(Session& s, const PlanArgs& a) {
  v1::PlanRequest req;
  if (!a.request_file.empty()) LoadRequestFile(a.request_file, &req, "--request");
  s.Header(&req);
  if (!s.options().robot.empty()) req.set_robot(s.options().robot);
  if (!a.group.empty()) req.set_group(a.group);
  if (req.group().empty()) throw UsageError("plan: --group is required (or \"group\" in the --request file)");

  const int goals = (!a.goal.empty() ? 1 : 0) + (!a.goal_poses.empty() ? 1 : 0) + (!a.task.empty() ? 1 : 0);
  if (goals > 1) throw UsageError("plan: give one goal: --goal, --goal-pose or --task (got " + std::to_string(goals) + ")");
  if (goals == 0 && !req.has_goal()) {
    throw UsageError("plan: a goal is required: --goal STATE, --goal-pose LINK=POSE, --task NAME or \"goal\" in --request");
  }
  if (!a.start.empty()) *req.mutable_start_state() = ResolveJointState(s, a.start, "--start");
  if (!a.goal.empty()) {
    // A named goal state becomes the group's values; numbers and JOINT=VALUE pass as written.
    std::vector<std::string> joints;
    if (!TryParseNumbers(a.goal) && a.goal.find('=') == std::string::npos) joints = GroupJoints(s, req.group());
    *req.mutable_goal()->mutable_joint_state() = ResolveJointState(s, a.goal, "--goal", joints.empty() ? nullptr : &joints);
  }
  if (!a.goal_poses.empty()) {
    auto* poses = req.mutable_goal()->mutable_pose();
    for (const auto& text : a.goal_poses) {
      auto [link, pose] = ParseKeyValue(text, "--goal-pose");
      auto* g = poses->add_goals();
      g->set_link(link);
      *g->mutable_pose() = ParsePose(pose, "--goal-pose (" + link + ")");
      g->set_frame(a.goal_frame);
      g->set_position_tolerance(a.position_tolerance);
      g->set_orientation_tolerance(a.orientation_tolerance);
    }
  }
  if (!a.task.empty()) {
    auto* t = req.mutable_goal()->mutable_task();
    t->set_task(a.task);
    for (const auto& p : a.task_params) {
      auto [k, v] = ParseKeyValue(p, "--task-param");
      (*t->mutable_parameters())[k] = v;
    }
  }
  if (!a.task_objects.empty()) {
    if (req.goal().goal_case() != v1::PlanGoal::kTask) {
      throw UsageError("--task-object: needs a task goal (--task NAME, or a \"task\" goal in --request)");
    }
    for (const auto& p : a.task_objects) {
      auto [k, v] = ParseKeyValue(p, "--task-object");
      (*req.mutable_goal()->mutable_task()->mutable_scene_objects())[k] = v;
    }
  }
  if (!a.planner.empty()) req.set_planner(a.planner);
  for (const auto& p : a.planner_params) {
    auto [k, v] = ParseKeyValue(p, "--param");
    (*req.mutable_planner_params())[k] = v;
  }
  if (!a.model.empty()) req.set_model(a.model);
  if (a.time >= 0) req.set_allowed_time_s(a.time);
  if (a.instances >= 0) req.set_num_instances(a.instances);
  if (a.seed_given) req.set_seed(a.seed);
  if (a.deterministic) req.set_deterministic(true);
  if (a.no_simplify) req.set_simplify(false);
  for (const auto& p : a.allow) *req.add_allowed_collisions() = ParseAllowedCollision(p, "--allow");
  if (a.expected_scene_version) req.set_expected_scene_version(a.expected_scene_version);
  if (a.velocity_scaling > 0) req.set_velocity_scaling(a.velocity_scaling);
  if (a.acceleration_scaling > 0) req.set_acceleration_scaling(a.acceleration_scaling);
  if (!a.padding.empty()) {
    const std::vector<double> v = ParseNumbers(a.padding, "--padding");
    if (v.empty() || v.size() > 2) {
      throw UsageError("--padding: expected PLANNING[,VALIDATION] margins in m, got '" + a.padding + "'");
    }
    req.mutable_padding()->set_planning_margin(v[0]);
    // One value: validation at the smaller of it and the server's default 0.002 m.
    req.mutable_padding()->set_validation_margin(v.size() == 2 ? v[1] : std::min(v[0], 0.002));
  }
  if (a.no_timing) req.set_time_parameterise(false);
  if (a.no_direct) req.set_try_direct_motion(false);
  if (a.rate_hz > 0) req.set_trajectory_rate_hz(a.rate_hz);
  if (!a.table_frame.empty()) req.mutable_approach()->set_table_frame(a.table_frame);
  if (a.base_step > 0) req.mutable_approach()->set_base_step_m(a.base_step);
  if (a.upper_body_step > 0) req.mutable_approach()->set_upper_body_step_rad(a.upper_body_step);
  if (!a.pregrasp_model.empty()) req.mutable_hand_arm()->set_pregrasp_model(a.pregrasp_model);
  if (!a.family_models.empty()) {
    req.mutable_hand_arm()->clear_family_models();
    for (const auto& m : a.family_models) req.mutable_hand_arm()->add_family_models(m);
  }
  return req;
}

std::string Metric(double v, int digits = 4) { return v < 0 ? "n/a" : Num(v, digits); }

void PrintResult(const v1::PlanResult& r, bool print_path, bool print_trajectory) {
  const auto& m = r.metrics();
  Line("status", v1::Status_Code_Name(r.status().code()) + (r.status().reason().empty() ? "" : ": " + r.status().reason()));
  Line("planner", r.planner().empty() ? "-" : r.planner());
  std::string model = r.model().empty() ? "-" : r.model();
  if (r.model_revision()) model += " (revision " + std::to_string(r.model_revision()) + ", sha256 " + r.model_sha256().substr(0, 12) + ")";
  Line("model", model);
  if (r.model_choices_size() > 0) {
    std::vector<std::string> c;
    for (const auto& mc : r.model_choices()) c.push_back(mc.model() + " " + Num(mc.likeness(), 3));
    Line("auto choices", Join(c, ", "));
  }
  const auto& t = r.trajectory();
  if (t.points_size() > 0) {
    const double duration = t.points(t.points_size() - 1).time_from_start_s();
    Line("path", std::to_string(t.points_size()) + " points, " + std::to_string(t.joint_names_size()) +
                     " joints, length " + Num(m.path_length(), 4) + " rad" +
                     (duration > 0 ? ", duration " + Num(duration, 4) + " s" : ""));
  } else {
    Line("path", "none");
  }
  const auto& timed = r.timed_trajectory();
  if (timed.points_size() > 0) {
    Line("trajectory", std::to_string(timed.points_size()) + " points at " + Num(r.trajectory_rate_hz(), 4) +
                           " Hz, duration " + Num(r.trajectory_duration_s(), 4) +
                           " s (time-optimal, validated)");
  }
  Line("planning time", Fixed(m.planning_time_s(), 4) + " s (queries " + Fixed(m.query_selection_time_s(), 4) +
                            ", solve " + Fixed(m.solve_time_s(), 4) + ", simplify " + Fixed(m.simplify_time_s(), 4) +
                            ", TOTG " + Fixed(m.time_parameterisation_s(), 4) + ")");
  Line("search", std::to_string(m.iterations()) + " iterations, " + std::to_string(m.tree_nodes()) + " nodes, " +
                     std::to_string(m.collision_checks()) + " collision checks, valid motion rate " +
                     Num(m.valid_motion_rate(), 3));
  Line("synergy metrics", "in B_k " + (m.fraction_in_box() < 0 ? std::string("n/a") : Fixed(100 * m.fraction_in_box(), 1) + " %") +
                              ", H " + Metric(m.human_likeness()) + ", U " + Metric(m.upstream()));
  Line("queries", std::to_string(m.num_queries()) + " raced, " + std::to_string(m.num_valid_queries()) + " valid");
  Line("seed", std::to_string(r.seed()) +
                  (r.direct_motion()             ? " (the straight motion was free: no planner instance ran)"
                   : r.winning_instance() >= 0 ? " (instance " + std::to_string(r.winning_instance()) + " won)"
                                               : ""));
  Line("scene version", std::to_string(r.scene_version()));
  if (r.has_hand_arm()) {
    const auto& h = r.hand_arm();
    std::vector<std::string> families;
    for (int f = 0; f < h.family_models_size(); ++f)
      families.push_back(std::to_string(f + 1) + " " + h.family_models(f));
    Line("grasp", (h.grasp_index() < 0 ? std::string("none reached")
                                       : "grasps[" + std::to_string(h.grasp_index()) + "]" +
                                             (h.grasp_name().empty() ? "" : " '" + h.grasp_name() + "'") +
                                             ", family " + std::to_string(h.family())) +
                      " (" + std::to_string(h.num_goal_configurations()) + " goal configurations)");
    Line("hand boxes", "pre-grasp " + h.pregrasp_model() + "; families " + Join(families, ", "));
  }
  for (const auto& c : r.carried_objects()) {
    // What the plan's world held besides the scene version: the object in the hand.
    Line("carried", c.object() + " in the " + c.hand() + " hand (grasp " + c.grasp() + ", on " +
                        c.attached().link() + "; " +
                        (c.scene_object().empty() ? "geometry from the task (" + c.geometry_source() + ")"
                                                  : "scene object '" + c.scene_object() + "' carried") +
                        ")");
  }
  if (print_path && t.points_size() > 0) {
    std::vector<std::string> names(t.joint_names().begin(), t.joint_names().end());
    std::cout << "joints: " << Join(names, " ") << "\n";
    for (int i = 0; i < t.points_size(); ++i) {
      std::printf("  %4d  t=%8.4f  %s\n", i, t.points(i).time_from_start_s(), FormatValues(t.points(i).positions(), 5).c_str());
    }
  }
  if (print_trajectory && timed.points_size() > 0) {
    std::vector<std::string> names(timed.joint_names().begin(), timed.joint_names().end());
    std::cout << "trajectory joints: " << Join(names, " ") << "\n";
    for (int i = 0; i < timed.points_size(); ++i) {
      const auto& pt = timed.points(i);
      std::printf("  %4d  t=%8.4f  q %s  qd %s\n", i, pt.time_from_start_s(),
                  FormatValues(pt.positions(), 5).c_str(), FormatValues(pt.velocities(), 4).c_str());
    }
  }
  std::cout << std::flush;
}

// The live line: rewritten in place on a terminal, one line per phase otherwise.
class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1) {}
  ~ProgressLine() { Done(); }
  void Show(const v1::PlanEvent::Progress& p) {
    if (!enabled_) return;
    std::string phase = v1::PlanEvent::Progress::Phase_Name(p.phase());
    for (char& c : phase) c = static_cast<char>(c == '_' ? ' ' : std::tolower(static_cast<unsigned char>(c)));
    const std::string text = phase + "  " + Fixed(p.elapsed_s(), 2) + " s  " + std::to_string(p.running_instances()) +
                             " instances  " + std::to_string(p.iterations()) + " iterations  " +
                             std::to_string(p.tree_nodes()) + " nodes" +
                             (p.best_cost() > 0 ? "  best cost " + Num(p.best_cost(), 4) : "");
    if (tty_) {
      std::cerr << "\r\033[K" << text << std::flush;
      shown_ = true;
    } else if (p.phase() != last_phase_) {
      std::cerr << "progress: " << text << "\n";
    }
    last_phase_ = p.phase();
  }
  void Done() {
    if (shown_) std::cerr << "\r\033[K" << std::flush;
    shown_ = false;
  }

 private:
  bool enabled_;
  bool tty_;
  bool shown_ = false;
  v1::PlanEvent::Progress::Phase last_phase_ = v1::PlanEvent::Progress::PHASE_UNSPECIFIED;
};

int Plan(Session& s, const PlanArgs& a) {
  const v1::PlanRequest req = BuildRequest(s, a);
  v1::PlanResponse response;
  if (a.unary) {
    response = s.Call<v1::PlanResponse>(
        "Planning.Plan", [&](grpc::ClientContext* c, v1::PlanResponse* o) { return s.planning().Plan(c, req, o); });
  } else {
    auto ctx = s.Context();
    auto reader = s.planning().PlanWithProgress(ctx.get(), req);
    ProgressLine progress(!s.json() && s.options().progress);
    v1::PlanEvent event;
    bool have_result = false;
    while (reader->Read(&event)) {
      *response.mutable_header() = event.header();
      if (event.has_progress()) progress.Show(event.progress());
      if (event.has_result()) {
        *response.mutable_result() = event.result();
        have_result = true;
      }
    }
    progress.Done();
    const grpc::Status status = reader->Finish();
    if (!status.ok()) throw RpcError("Planning.PlanWithProgress", status);
    if (!have_result) {
      throw RpcError("Planning.PlanWithProgress",
                     grpc::Status(grpc::StatusCode::INTERNAL, "the stream ended without a result event"));
    }
  }
  if (!a.save.empty()) {
    std::ofstream out(a.save);
    out << ToJson(response) << "\n";
    if (!out) throw UsageError("--save: cannot write '" + a.save + "'");
  }
  const int code = response.result().status().code() == v1::Status::SUCCESS ? kExitOk : kExitNegative;
  if (s.json()) {
    PrintJson(response);
    return code;
  }
  PrintResult(response.result(), a.print_path, a.print_trajectory);
  PrintHeader(s, response.header());
  return code;
}

}  // namespace

void AddPlanCommand(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  auto a = std::make_shared<PlanArgs>();
  CLI::App* p = app.add_subcommand("plan", "Plan a motion for a group (Planning service); exit 1 when no path was found");
  p->add_option("--request", a->request_file,
                std::string("PlanRequest file, JSON") + (YamlSupported() ? " or YAML" : "") +
                    " (protobuf JSON mapping); flags given as well override its fields");
  p->add_option("--group", a->group, "planning group: left_arm, arms, upper_body, whole_body, ...");
  p->add_option("--start", a->start, "start state: a named state, JOINT=VALUE,... over home, or the group's values (default home)");
  p->add_option("--goal", a->goal, "goal state: a named state (its values for the group), JOINT=VALUE,... or the group's values");
  p->add_option("--goal-pose", a->goal_poses, "pose goal LINK=x,y,z[,qw,qx,qy,qz] (repeatable: one per hand)");
  p->add_option("--goal-frame", a->goal_frame, "frame of --goal-pose: world (default), a scene frame or object");
  p->add_option("--position-tolerance", a->position_tolerance, "pose goal position tolerance, m (default 0.001)");
  p->add_option("--orientation-tolerance", a->orientation_tolerance, "pose goal rotation tolerance, rad (default 0.01)");
  p->add_option("--task", a->task, "a named task goal (assembly, pouring, box, bottle, ...)");
  p->add_option("--task-param", a->task_params, "task parameter KEY=VALUE (repeatable)");
  p->add_option(
      "--task-object", a->task_objects,
      "TASK_OBJECT=SCENE_OBJECT: the scene object a task object is, where the names differ (repeatable)");
  p->add_option("--planner", a->planner, "planner: auto (default), a synergy planner (zos_rrtconnect, fos_bkpiece, ...) or an OMPL baseline (rrtconnect, ...)");
  p->add_option("--param", a->planner_params, "planner parameter NAME=VALUE (repeatable)");
  p->add_option("--model", a->model, "synergy model: auto (default: by task likeness), a model name, or none");
  p->add_option("--time", a->time, "planning time budget, s (default the smaller of 5 s and the deadline)");
  p->add_option("--instances", a->instances, "racing planner instances (default one per server worker)");
  p->add_option("--seed", a->seed, "random seed (default drawn by the server and printed)")
      ->each([a](const std::string&) { a->seed_given = true; });
  p->add_flag("--deterministic", a->deterministic, "same request + seed + scene version gives the same path (slower)");
  p->add_flag("--no-simplify", a->no_simplify, "keep the raw path (no shortcutting and smoothing)");
  p->add_option("--allow", a->allow, "allowed contact BODY:BODY for this plan (repeatable; '*' is any body)");
  p->add_option("--expected-scene-version", a->expected_scene_version, "refuse unless this scene version is current");
  p->add_option("--velocity-scaling", a->velocity_scaling, "time parameterisation velocity scale, (0, 1] (default 1)");
  p->add_option("--acceleration-scaling", a->acceleration_scaling, "time parameterisation acceleration scale, (0, 1] (default 1)");
  p->add_option(
      "--padding", a->padding,
      "this plan's padding PLANNING[,VALIDATION] in m (default the scene's; the scene keeps its own)");
  p->add_flag("--no-timing", a->no_timing, "return the path only, no time-parameterised trajectory");
  p->add_flag("--no-direct", a->no_direct,
              "always race the planners, even when the straight motion from start to goal is free");
  p->add_option("--rate", a->rate_hz, "sampling rate of the timed trajectory, Hz (default 125)");
  p->add_flag("--unary", a->unary, "call Planning.Plan (no progress events) instead of PlanWithProgress");
  p->add_flag("--path", a->print_path, "print every waypoint of the path");
  p->add_flag("--trajectory", a->print_trajectory,
              "print every point of the timed trajectory (time, positions, velocities)");
  p->add_option("--table-frame", a->table_frame,
                "planner approach: scene frame or object of the sector tree's table frame (default table)");
  p->add_option("--base-step", a->base_step,
                "planner approach: largest base step ε_χ, m, (0, 10] (default 0.3)");
  p->add_option("--upper-body-step", a->upper_body_step,
                "planner approach: largest upper-body step ε_θ, rad, [0.01, 10] (default the range, 1)");
  p->add_option("--pregrasp-model", a->pregrasp_model,
                "planner hand_arm: pre-grasp model, a name, auto (default: grasp_pregrasp) or none");
  p->add_option(
      "--family-model", a->family_models,
      "planner hand_arm: model of grasp family 1, 2, ... in order (repeatable; auto: grasp_family<f>, none)");
  p->add_option("--save", a->save, "also write the PlanResponse as JSON to this file (input of `evaluate --path`)");
  p->footer(
      "Examples:\n"
      "  synergos plan --group arms --start home --goal ready --planner zos_rrtconnect --model auto --time 1 "
      "--instances 4 --seed 7\n"
      "  synergos plan --request clients/examples/demo_plan.json\n"
      "  synergos plan --request demo_plan.json --seed 11 --json > plan.json\n"
      "  synergos plan --group left_arm --goal-pose left_palm_link=0.5,0.3,1.0,0,1,0,0 --model none "
      "--planner rrtconnect\n"
      "  synergos plan --group mobile_upper_body --start base_x_joint=-1,base_y_joint=0.3 --goal home "
      "--planner approach --model approach --base-step 0.3\n"
      "  synergos plan --request grasp_plan.json --planner hand_arm --family-model grasp_family1 "
      "--family-model none   (goal.grasps in the file, each grasp with its family)\n"
      "  synergos plan --group arms --task pouring --model pouring --planner zos_rrtconnect --instances 4\n"
      "A task goal carries the objects its hands hold at the start (printed as 'carried'); their scene "
      "copies are left out of that plan only.\n"
      "Named states (home, ready, ...) are fetched with Robot.GetNamedState; the goal takes the group's "
      "values.\n"
      "An unknown --planner is refused by the server with the list of planner ids.");
  cmds.On(p, [&s, a] { return Plan(s, *a); });
}

}  // namespace synergos::cli
