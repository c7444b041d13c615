// `synergos execute`, `synergos stop`, `synergos controllers`: the Execution service. `execute`
// sends Execution.Execute and follows WatchExecution with a live progress line until the execution
// has ended and its controllers are at rest.
#include <unistd.h>

#include <cctype>
#include <fstream>
#include <iostream>

#include "cli/commands.h"
#include "cli/output.h"
#include "cli/request_file.h"
#include "cli/values.h"

namespace synergos::cli {
namespace {

struct ExecuteArgs {
  std::string request_file;
  std::string plan_file;
  std::string group;
  std::string start;
  std::string goal;
  std::vector<std::string> controllers;
  double velocity_scaling = 0.0;
  double acceleration_scaling = 0.0;
  bool jerk_limited = false;
  double tolerance = 0.0;
  double start_delay = 0.0;
  bool no_wait = false;
  std::string watch;
};

std::string StateName(v1::ExecutionStatus::State s) {
  return v1::ExecutionStatus::State_Name(s);
}

// The joints' current positions as the controllers report them (Execution.ListControllers).
std::vector<double> ReportedPositions(Session& s, const std::vector<std::string>& joints) {
  v1::ListControllersRequest req;
  s.Header(&req);
  const auto resp = s.Call<v1::ListControllersResponse>(
      "Execution.ListControllers", [&](grpc::ClientContext* c, v1::ListControllersResponse* o) {
        return s.execution().ListControllers(c, req, o);
      });
  std::vector<double> out;
  for (const std::string& j : joints) {
    bool found = false;
    for (const auto& c : resp.controllers()) {
      for (int k = 0; k < c.joint_names_size() && k < c.positions_size(); ++k) {
        if (c.joint_names(k) == j) {
          out.push_back(c.positions(k));
          found = true;
        }
      }
    }
    if (!found) {
      throw UsageError("execute: no connected controller reports joint '" + j +
                       "' (start the controllers, or give --start)");
    }
  }
  return out;
}

v1::ExecuteRequest BuildRequest(Session& s, const ExecuteArgs& a) {
  v1::ExecuteRequest req;
  if (!a.request_file.empty()) LoadRequestFile(a.request_file, &req, "--request");
  s.Header(&req);
  if (!s.options().robot.empty()) req.set_robot(s.options().robot);
  const int sources = (!a.plan_file.empty() ? 1 : 0) + (!a.goal.empty() ? 1 : 0);
  if (sources > 1) throw UsageError("execute: give one motion: --plan FILE or --group with --goal");
  if (!a.plan_file.empty()) {
    v1::PlanResponse plan;
    LoadRequestFile(a.plan_file, &plan, "--plan");
    if (plan.result().trajectory().points_size() == 0) {
      throw UsageError("--plan: '" + a.plan_file + "' holds no path (result.trajectory is empty)");
    }
    *req.mutable_trajectory() = plan.result().trajectory();
  } else if (!a.goal.empty()) {
    if (a.group.empty()) throw UsageError("execute: --goal needs --group");
    const std::vector<std::string> joints = GroupJoints(s, a.group);
    auto* t = req.mutable_trajectory();
    for (const auto& j : joints) t->add_joint_names(j);
    auto* p0 = t->add_points();
    if (a.start.empty()) {
      for (double v : ReportedPositions(s, joints)) p0->add_positions(v);
    } else {
      const v1::JointState st = ResolveJointState(s, a.start, "--start", &joints);
      *p0->mutable_positions() = st.positions();
    }
    const v1::JointState goal = ResolveJointState(s, a.goal, "--goal", &joints);
    *t->add_points()->mutable_positions() = goal.positions();
  } else if (req.trajectory().points_size() == 0) {
    throw UsageError(
        "execute: a motion is required: --plan FILE (from `plan --save`), --group G --goal STATE, or "
        "\"trajectory\" in --request");
  }
  for (const auto& c : a.controllers) req.add_controllers(c);
  if (a.velocity_scaling > 0) req.mutable_timing()->set_velocity_scaling(a.velocity_scaling);
  if (a.acceleration_scaling > 0) req.mutable_timing()->set_acceleration_scaling(a.acceleration_scaling);
  if (a.jerk_limited) req.mutable_timing()->set_profile(v1::Timing::JERK_LIMITED);
  if (a.tolerance > 0) req.set_path_tolerance(a.tolerance);
  if (a.start_delay > 0) req.set_start_delay_s(a.start_delay);
  return req;
}

void PrintStatus(const v1::ExecutionStatus& st) {
  Line("execution", st.execution_id());
  Line("state", StateName(st.state()) + (st.reason().empty() ? "" : ": " + st.reason()));
  std::vector<std::string> c(st.controllers().begin(), st.controllers().end());
  Line("controllers", Join(c, ", "));
  Line("duration", Fixed(st.duration_s(), 3) + " s (elapsed " + Fixed(st.elapsed_s(), 3) + " s)");
  if (st.stop_start_time_s() > 0) {
    Line("stop", "began " + Fixed(st.stop_start_time_s() - st.end_time_s(), 3) +
                     " s after the decision, at rest " +
                     Fixed(st.stop_end_time_s() - st.stop_start_time_s(), 3) + " s later");
  }
  Line("max deviation", Num(st.max_deviation(), 3));
  Line("scene version", std::to_string(st.scene_version()));
  std::cout << std::flush;
}

class ProgressLine {
 public:
  explicit ProgressLine(bool enabled) : enabled_(enabled), tty_(::isatty(STDERR_FILENO) == 1) {}
  ~ProgressLine() { Done(); }
  void Show(const v1::ExecutionStatus& st) {
    if (!enabled_) return;
    const double pct = st.duration_s() > 0 ? 100.0 * st.elapsed_s() / st.duration_s() : 100.0;
    std::string text = StateName(st.state()) + "  " + Fixed(st.elapsed_s(), 2) + " / " +
                       Fixed(st.duration_s(), 2) + " s  (" + Fixed(pct, 0) + " %)  max deviation " +
                       Num(st.max_deviation(), 2);
    if (st.settled()) text += "  at rest";
    if (tty_) {
      std::cerr << "\r\033[K" << text << std::flush;
      shown_ = true;
    } else if (st.state() != last_ || (st.settled() && !settled_)) {
      std::cerr << "progress: " << text << "\n";
    }
    last_ = st.state();
    settled_ = st.settled();
  }
  void Done() {
    if (shown_) std::cerr << "\r\033[K" << std::flush;
    shown_ = false;
  }

 private:
  bool enabled_, tty_, shown_ = false, settled_ = false;
  v1::ExecutionStatus::State last_ = v1::ExecutionStatus::STATE_UNSPECIFIED;
};

int ExitFor(const v1::ExecutionStatus& st) {
  return st.state() == v1::ExecutionStatus::SUCCEEDED ? kExitOk : kExitNegative;
}

// Follows an execution to its end; returns its last status.
v1::ExecutionStatus Watch(Session& s, const std::string& id) {
  v1::WatchExecutionRequest req;
  s.Header(&req);
  req.set_execution_id(id);
  // The watch lasts as long as the execution (a --timeout bounds it).
  auto ctx = s.Context();
  auto reader = s.execution().WatchExecution(ctx.get(), req);
  ProgressLine progress(!s.json() && s.options().progress);
  v1::ExecutionEvent event;
  v1::ExecutionStatus last;
  while (reader->Read(&event)) {
    last = event.status();
    progress.Show(last);
  }
  progress.Done();
  const grpc::Status status = reader->Finish();
  if (!status.ok()) throw RpcError("Execution.WatchExecution", status);
  return last;
}

int Execute(Session& s, const ExecuteArgs& a) {
  v1::ExecutionStatus st;
  if (!a.watch.empty()) {
    st = Watch(s, a.watch);
  } else {
    const v1::ExecuteRequest req = BuildRequest(s, a);
    const auto resp = s.Call<v1::ExecuteResponse>(
        "Execution.Execute",
        [&](grpc::ClientContext* c, v1::ExecuteResponse* o) { return s.execution().Execute(c, req, o); });
    if (!s.json() && !a.no_wait) std::cerr << "accepted: " << resp.execution_id() << "\n";
    if (a.no_wait) {
      if (s.json()) {
        PrintJson(resp);
      } else {
        PrintStatus(resp.status());
        PrintHeader(s, resp.header());
      }
      return kExitOk;
    }
    st = Watch(s, resp.execution_id());
  }
  if (s.json()) {
    PrintJson(st);
  } else {
    PrintStatus(st);
  }
  return ExitFor(st);
}

int Stop(Session& s, const std::string& id) {
  v1::StopRequest req;
  s.Header(&req);
  req.set_execution_id(id);
  const auto resp = s.Call<v1::StopResponse>(
      "Execution.Stop",
      [&](grpc::ClientContext* c, v1::StopResponse* o) { return s.execution().Stop(c, req, o); });
  if (s.json()) {
    PrintJson(resp);
  } else {
    PrintStatus(resp.status());
    PrintHeader(s, resp.header());
  }
  // Stopped now, or it had already ended: either way nothing moves on its account any more.
  return kExitOk;
}

int Controllers(Session& s) {
  v1::ListControllersRequest req;
  s.Header(&req);
  const auto resp = s.Call<v1::ListControllersResponse>(
      "Execution.ListControllers", [&](grpc::ClientContext* c, v1::ListControllersResponse* o) {
        return s.execution().ListControllers(c, req, o);
      });
  if (s.json()) {
    PrintJson(resp);
    return kExitOk;
  }
  if (resp.controllers_size() == 0) std::cout << "no controllers connected\n";
  for (const auto& c : resp.controllers()) {
    std::cout << c.controller_id() << ": " << c.joint_names_size() << " joints at " << Num(c.rate_hz())
              << " Hz, offset " << Num(c.clock_offset_s(), 4) << " s, last state "
              << Fixed(1000 * c.last_state_age_s(), 1) << " ms ago"
              << (c.execution_id().empty() ? "" : ", running " + c.execution_id()) << "\n";
  }
  return kExitOk;
}

}  // namespace

void AddExecuteCommands(CLI::App& app, Commands& cmds) {
  Session& s = *cmds.session;
  auto a = std::make_shared<ExecuteArgs>();
  CLI::App* e = app.add_subcommand(
      "execute",
      "Run a path on the robot's controllers (Execution service) and follow it; exit 1 unless SUCCEEDED");
  e->add_option("--request", a->request_file,
                std::string("ExecuteRequest file, JSON") + (YamlSupported() ? " or YAML" : "") +
                    "; flags given as well override its fields");
  e->add_option("--plan", a->plan_file, "a PlanResponse saved by `synergos plan --save FILE`: run its path");
  e->add_option("--group", a->group, "with --goal: a straight path of this group's joints");
  e->add_option("--start", a->start,
                "start of the --goal path (default: the positions the controllers report)");
  e->add_option("--goal", a->goal, "goal of the path: a named state, JOINT=VALUE,... or the group's values");
  e->add_option("--controller", a->controllers,
                "controller id (repeatable; default: those driving the path's joints)");
  e->add_option("--velocity-scaling", a->velocity_scaling,
                "timing: velocity limit factor, (0, 1] (default 1)");
  e->add_option("--acceleration-scaling", a->acceleration_scaling,
                "timing: acceleration limit factor, (0, 1] (default 1)");
  e->add_flag("--jerk-limited", a->jerk_limited, "timing: jerk-limited profile (stops at every waypoint)");
  e->add_option("--tolerance", a->tolerance, "path tolerance, rad (default 0.001): deviation that aborts");
  e->add_option("--start-delay", a->start_delay, "start this many seconds after acceptance (default 0.2)");
  e->add_flag("--no-wait", a->no_wait,
              "print the accepted execution and return (exit 0) instead of following it");
  e->add_option("--watch", a->watch, "follow an execution already running (by id) instead of starting one");
  e->footer(
      "Progress: one status line (state, elapsed / duration, largest deviation) rewritten on a terminal.\n"
      "Exit codes: 0 SUCCEEDED; 1 ABORTED or STOPPED (the reason is printed); 3 refused (busy controller,\n"
      "bad path, validation gate); others as `synergos --help`.\n"
      "Examples:\n"
      "  synergos execute --group left_arm --goal ready --velocity-scaling 0.5\n"
      "  synergos plan --group arms --goal ready --save plan.json && synergos execute --plan plan.json\n"
      "  synergos execute --plan plan.json --no-wait --json | jq -r .execution_id");
  cmds.On(e, [&s, a] { return Execute(s, *a); });

  auto id = std::make_shared<std::string>();
  CLI::App* st =
      app.add_subcommand("stop", "Stop an execution: every controller decelerates to rest within its limits");
  st->add_option("execution_id", *id, "the execution's id (exec-<n>)")->required();
  st->footer(
      "Exit 0 once the stop is commanded (or the execution had already ended).\nExample:\n  synergos stop "
      "exec-3");
  cmds.On(st, [&s, id] { return Stop(s, *id); });

  CLI::App* c = app.add_subcommand("controllers", "The connected controllers (Execution.ListControllers)");
  c->footer("Example:\n  synergos controllers --json");
  cmds.On(c, [&s] { return Controllers(s); });
}

}  // namespace synergos::cli
