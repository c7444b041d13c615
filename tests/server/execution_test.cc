// The Execution service over the real synergosd and real synergos-controller-sim processes on
// loopback (docs/execution.md): a successful execution, the reaction to each injected fault within
// the documented bound (heartbeat timeout 0.2 s + 0.05 s), a two-controller start within one
// control period, the busy-controller refusal, a stop that stays within the limits (finite
// differences of what the simulator received), a scene update that makes the rest of the path
// collide, and bad input naming the field.
//
// The simulators log what they receive and when (their clock = the host's monotonic clock plus
// their --clock-offset, the same clock as the server's and this test's on one Linux host), so the
// reaction times below are measured from the simulators' own records.

#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "core/robot/robot_model.h"
#include "server_process.h"
#include "synergos/v1/execution.grpc.pb.h"
#include "synergos/v1/robot.grpc.pb.h"
#include "synergos/v1/scene.grpc.pb.h"

namespace synergos {
namespace {

namespace v1 = synergos::v1;
using json = nlohmann::json;

// The documented reaction bound: heartbeat timeout + 50 ms.
constexpr double kReactionBound = 0.25;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

robot::RobotModelPtr Madar() {
  static robot::RobotModelPtr model =
      robot::RobotModel::Load(std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/madar.urdf",
                              std::string(SYNERGOS_TEST_ROBOTS_DIR) + "/madar/madar.groups.xml");
  return model;
}

std::vector<std::string> GroupJoints(const std::string& group) {
  const robot::RobotModel& m = *Madar();
  std::vector<std::string> names;
  for (int v : m.FindGroup(group).variables) names.push_back(m.variables()[static_cast<std::size_t>(v)].name);
  return names;
}

std::vector<double> NamedValues(const std::string& state, const std::vector<std::string>& joints) {
  const robot::RobotModel& m = *Madar();
  Eigen::VectorXd full = m.HomeState();
  const robot::NamedState& ns = m.FindNamedState(state);
  const robot::Group& g = m.FindGroup(ns.group);
  m.SetGroupValues(g, ns.values, full);
  std::vector<double> out;
  for (const auto& j : joints) out.push_back(full[m.FindVariable(j)]);
  return out;
}

class SimProcess {
 public:
  SimProcess(const std::string& server, const std::string& dir, const std::string& id,
             std::vector<std::string> extra)
      : log_(dir + "/" + id + ".jsonl") {
    std::vector<std::string> args = {
        SYNERGOS_CONTROLLER_SIM_PATH, "--server", server, "--id", id, "--log", log_, "-q"};
    args.insert(args.end(), extra.begin(), extra.end());
    pid_ = test::Spawn(std::move(args));
  }
  ~SimProcess() { Stop(); }
  /// SIGTERM (if still running) and the exit code.
  int Stop() {
    if (pid_ <= 0) return exit_code_;
    ::kill(pid_, SIGTERM);
    return Wait();
  }
  int Wait() {
    if (pid_ <= 0) return exit_code_;
    int status = 0;
    ::waitpid(pid_, &status, 0);
    pid_ = -1;
    exit_code_ = test::ExitCode(status);
    return exit_code_;
  }
  std::vector<json> Log() const {
    std::vector<json> out;
    std::ifstream in(log_);
    std::string line;
    while (std::getline(in, line)) {
      if (!line.empty()) out.push_back(json::parse(line));
    }
    return out;
  }
  std::vector<json> Events(const std::string& ev) const {
    std::vector<json> out;
    for (const json& j : Log()) {
      if (j["ev"] == ev) out.push_back(j);
    }
    return out;
  }

 private:
  std::string log_;
  pid_t pid_ = -1;
  int exit_code_ = -1;
};

class ExecutionTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(test::MakeTempDir("synergos-exec"));
    server_ = new test::ServerProcess(*dir_, {"--workers", "2"});
    exec_ = v1::Execution::NewStub(server_->channel()).release();
    scene_ = v1::Scene::NewStub(server_->channel()).release();
    robot_ = v1::Robot::NewStub(server_->channel()).release();
  }
  static void TearDownTestSuite() {
    delete exec_;
    delete scene_;
    delete robot_;
    delete server_;
    std::system(("rm -rf '" + *dir_ + "'").c_str());
    delete dir_;
  }
  void TearDown() override {
    sims_.clear();
    WaitControllersGone();
  }

  static std::unique_ptr<grpc::ClientContext> Ctx(double seconds = 10) {
    auto c = std::make_unique<grpc::ClientContext>();
    c->set_deadline(std::chrono::system_clock::now() +
                    std::chrono::duration_cast<std::chrono::system_clock::duration>(
                        std::chrono::duration<double>(seconds)));
    return c;
  }

  SimProcess& StartSim(const std::string& id, const std::string& group, double rate, double offset,
                       std::vector<std::string> extra = {}) {
    std::vector<std::string> args = {
        "--group", group, "--rate", std::to_string(rate), "--clock-offset", std::to_string(offset)};
    args.insert(args.end(), extra.begin(), extra.end());
    sims_.push_back(std::make_unique<SimProcess>(server_->address(), *dir_, id, args));
    // Registered, reporting, and its clock offset estimated.
    const double give_up = Now() + 10;
    for (;;) {
      const auto list = Controllers();
      for (const auto& c : list.controllers()) {
        if (c.controller_id() == id && c.last_state_age_s() >= 0 && c.last_state_age_s() < 0.1 &&
            std::abs(c.clock_offset_s() - offset) < 1e-3) {
          return *sims_.back();
        }
      }
      if (Now() > give_up) {
        ADD_FAILURE() << "controller '" << id << "' did not register";
        return *sims_.back();
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  static v1::ListControllersResponse Controllers() {
    v1::ListControllersRequest req;
    v1::ListControllersResponse resp;
    EXPECT_TRUE(exec_->ListControllers(Ctx().get(), req, &resp).ok());
    return resp;
  }
  static void WaitControllersGone() {
    const double give_up = Now() + 5;
    while (Controllers().controllers_size() > 0 && Now() < give_up) {
      std::this_thread::sleep_for(std::chrono::milliseconds(10));
    }
  }

  // A path from the controllers' reported positions to `goal` (a named state), timed by the server.
  static v1::ExecuteRequest PathTo(const std::string& group, const std::string& goal, double scaling) {
    v1::ExecuteRequest req;
    req.mutable_header()->set_request_id("exec-test");
    const auto joints = GroupJoints(group);
    auto* t = req.mutable_trajectory();
    for (const auto& j : joints) t->add_joint_names(j);
    auto* p0 = t->add_points();
    const auto list = Controllers();
    for (const auto& j : joints) {
      for (const auto& c : list.controllers()) {
        for (int k = 0; k < c.joint_names_size(); ++k) {
          if (c.joint_names(k) == j) p0->add_positions(c.positions(k));
        }
      }
    }
    auto* p1 = t->add_points();
    for (double v : NamedValues(goal, joints)) p1->add_positions(v);
    req.mutable_timing()->set_velocity_scaling(scaling);
    req.mutable_timing()->set_acceleration_scaling(scaling);
    return req;
  }

  struct Watched {
    v1::ExecutionStatus last;
    double terminal_seen = 0.0;  // test clock when the first terminal event arrived
    std::vector<v1::ExecutionStatus> events;
  };
  static Watched Watch(const std::string& id) {
    v1::WatchExecutionRequest req;
    req.set_execution_id(id);
    auto ctx = Ctx(30);
    auto reader = exec_->WatchExecution(ctx.get(), req);
    Watched w;
    v1::ExecutionEvent e;
    while (reader->Read(&e)) {
      w.events.push_back(e.status());
      w.last = e.status();
      const auto s = e.status().state();
      if (w.terminal_seen == 0.0 &&
          (s == v1::ExecutionStatus::SUCCEEDED || s == v1::ExecutionStatus::ABORTED ||
           s == v1::ExecutionStatus::STOPPED)) {
        w.terminal_seen = Now();
      }
    }
    EXPECT_TRUE(reader->Finish().ok());
    return w;
  }

  static std::string Submit(const v1::ExecuteRequest& req, v1::ExecuteResponse* out = nullptr) {
    v1::ExecuteResponse resp;
    const grpc::Status st = exec_->Execute(Ctx().get(), req, &resp);
    EXPECT_TRUE(st.ok()) << st.error_message();
    if (out != nullptr) *out = resp;
    return resp.execution_id();
  }

  static std::string* dir_;
  static test::ServerProcess* server_;
  static v1::Execution::Stub* exec_;
  static v1::Scene::Stub* scene_;
  static v1::Robot::Stub* robot_;
  std::vector<std::unique_ptr<SimProcess>> sims_;
};

std::string* ExecutionTest::dir_ = nullptr;
test::ServerProcess* ExecutionTest::server_ = nullptr;
v1::Execution::Stub* ExecutionTest::exec_ = nullptr;
v1::Scene::Stub* ExecutionTest::scene_ = nullptr;
v1::Robot::Stub* ExecutionTest::robot_ = nullptr;

// The command stream a controller ended up with: trajectory points, cut where a STOP batch replaced
// them, then the stop's points. Times on the controller's clock.
struct Command {
  std::vector<double> t;
  std::vector<std::vector<double>> q;
  double stop_from = -1.0;  // time of the first stop point; -1 without a stop
  double stop_arrival = -1.0;
};
Command EffectiveCommands(const SimProcess& sim) {
  Command c;
  for (const json& b : sim.Events("batch")) {
    const bool stop = b["kind"] == "stop";
    if (stop && c.stop_arrival < 0) c.stop_arrival = b["arrival"];
    if (stop && !b["points"].empty()) {
      const double from = b["points"][0]["t"];
      while (!c.t.empty() && c.t.back() >= from) {
        c.t.pop_back();
        c.q.pop_back();
      }
      c.stop_from = from;
    }
    for (const json& p : b["points"]) {
      c.t.push_back(p["t"]);
      c.q.push_back(p["q"].get<std::vector<double>>());
    }
  }
  return c;
}

// Largest ratio of |finite-difference velocity| and |second divided difference| to the joints'
// limits over [from, to].
std::pair<double, double> LimitRatios(const Command& c, const std::vector<std::string>& joints,
                                      double from = -1e300, double to = 1e300) {
  const robot::RobotModel& m = *Madar();
  double rv = 0.0, ra = 0.0;
  for (std::size_t k = 1; k < c.t.size(); ++k) {
    if (c.t[k] < from || c.t[k - 1] > to) continue;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const auto& lim = m.variables()[static_cast<std::size_t>(m.FindVariable(joints[j]))].limits;
      const double dt = c.t[k] - c.t[k - 1];
      rv = std::max(rv, std::abs(c.q[k][j] - c.q[k - 1][j]) / dt / lim.max_velocity);
      if (k >= 2 && c.t[k - 2] >= from) {
        const double dt0 = c.t[k - 1] - c.t[k - 2];
        const double a =
            2.0 * ((c.q[k][j] - c.q[k - 1][j]) / dt - (c.q[k - 1][j] - c.q[k - 2][j]) / dt0) / (dt + dt0);
        ra = std::max(ra, std::abs(a) / lim.max_acceleration);
      }
    }
  }
  return {rv, ra};
}

TEST_F(ExecutionTest, SucceedsAndTheStreamStaysWithinTheLimits) {
  SimProcess& sim = StartSim("left_arm", "left_arm", 125, 0.0);
  const v1::ExecuteRequest req = PathTo("left_arm", "ready", 1.0);
  v1::ExecuteResponse resp;
  const std::string id = Submit(req, &resp);
  ASSERT_FALSE(id.empty());
  EXPECT_EQ(resp.status().state(), v1::ExecutionStatus::QUEUED);
  EXPECT_GT(resp.status().duration_s(), 0.3);
  const Watched w = Watch(id);
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::SUCCEEDED) << w.last.reason();
  EXPECT_TRUE(w.last.settled());
  EXPECT_LT(w.last.max_deviation(), 1e-3);
  bool saw_running = false;
  for (const auto& e : w.events) saw_running = saw_running || e.state() == v1::ExecutionStatus::RUNNING;
  EXPECT_TRUE(saw_running);
  // GetExecution agrees; the controller is free again.
  v1::GetExecutionRequest g;
  g.set_execution_id(id);
  v1::GetExecutionResponse gr;
  ASSERT_TRUE(exec_->GetExecution(Ctx().get(), g, &gr).ok());
  EXPECT_EQ(gr.status().state(), v1::ExecutionStatus::SUCCEEDED);
  EXPECT_EQ(Controllers().controllers(0).execution_id(), "");
  sim.Stop();
  // What the simulator received: within the limits, ending at the goal at rest.
  const Command c = EffectiveCommands(sim);
  ASSERT_GT(c.t.size(), 50u);
  EXPECT_LT(c.stop_from, 0.0);
  const auto joints = GroupJoints("left_arm");
  const auto [rv, ra] = LimitRatios(c, joints);
  EXPECT_LE(rv, 1.0 + 1e-6);
  EXPECT_LE(ra, 1.0 + 1e-6);
  const auto goal = NamedValues("ready", joints);
  for (std::size_t j = 0; j < joints.size(); ++j) EXPECT_NEAR(c.q.back()[j], goal[j], 1e-9);
  const auto exit = sim.Events("exit");
  ASSERT_EQ(exit.size(), 1u);
  for (std::size_t j = 0; j < joints.size(); ++j) EXPECT_NEAR(exit[0]["q"][j].get<double>(), goal[j], 1e-3);
}

TEST_F(ExecutionTest, TimedTrajectoryIsInterpolatedAndFollowed) {
  SimProcess& sim = StartSim("left_arm", "left_arm", 125, 0.0);
  // q(t) = q0 + d (3 s^2 - 2 s^3), s = t / T, d = ready - q0: a cubic from rest to rest, given at 4
  // points with
  // its exact velocities, so that the server's Hermite interpolation reproduces it.
  v1::ExecuteRequest req = PathTo("left_arm", "ready", 1.0);
  const auto joints = GroupJoints("left_arm");
  std::vector<double> q0(req.trajectory().points(0).positions().begin(),
                         req.trajectory().points(0).positions().end());
  const double T = 2.0;
  const auto ready = NamedValues("ready", joints);
  req.mutable_trajectory()->clear_points();
  req.clear_timing();
  for (double t : {0.0, 0.5, 1.3, T}) {
    const double s = t / T;
    auto* p = req.mutable_trajectory()->add_points();
    p->set_time_from_start_s(t);
    for (std::size_t j = 0; j < joints.size(); ++j) {
      const double d = ready[j] - q0[j];
      p->add_positions(q0[j] + d * (3 * s * s - 2 * s * s * s));
      p->add_velocities(d * (6 * s - 6 * s * s) / T);
    }
  }
  v1::ExecuteResponse resp;
  const std::string id = Submit(req, &resp);
  ASSERT_FALSE(id.empty());
  EXPECT_NEAR(resp.status().duration_s(), T, 1e-12);
  const Watched w = Watch(id);
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::SUCCEEDED) << w.last.reason();
  // A timed trajectory that is too fast for the limits: refused by the gate, naming the check.
  for (auto& p : *req.mutable_trajectory()->mutable_points()) {
    p.set_time_from_start_s(p.time_from_start_s() / 10);
    for (auto& v : *p.mutable_velocities()) v *= 10;
  }
  v1::ExecuteResponse refused;
  const grpc::Status st = exec_->Execute(Ctx().get(), req, &refused);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::INVALID_ARGUMENT);
  EXPECT_NE(st.error_message().find("trajectory: refused by the validation gate for controller 'left_arm'"),
            std::string::npos)
      << st.error_message();
  EXPECT_NE(st.error_message().find("velocity"), std::string::npos) << st.error_message();
  sim.Stop();
  const Command c = EffectiveCommands(sim);
  ASSERT_EQ(c.t.size(), 251u);  // 0, 1/125, ..., 2 s
  const double start = c.t.front();
  for (std::size_t k = 0; k < c.t.size(); ++k) {
    const double s = (c.t[k] - start) / T;
    for (std::size_t j = 0; j < joints.size(); ++j) {
      EXPECT_NEAR(c.q[k][j], q0[j] + (ready[j] - q0[j]) * (3 * s * s - 2 * s * s * s), 1e-9) << "point " << k;
    }
  }
}

TEST_F(ExecutionTest, TwoControllersAtDifferentRatesAndClocksStartTogether) {
  SimProcess& left = StartSim("left_arm", "left_arm", 125, 1000.0);
  SimProcess& right = StartSim("right_arm", "right_arm", 500, -3.5);
  const v1::ExecuteRequest req = PathTo("arms", "ready", 1.0);
  v1::ExecuteResponse resp;
  const std::string id = Submit(req, &resp);
  ASSERT_FALSE(id.empty());
  EXPECT_EQ(resp.status().controllers_size(), 2);
  const Watched w = Watch(id);
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::SUCCEEDED) << w.last.reason();
  left.Stop();
  right.Stop();
  const auto ls = left.Events("start"), rs = right.Events("start");
  ASSERT_EQ(ls.size(), 1u);
  ASSERT_EQ(rs.size(), 1u);
  // On the common clock (each simulator's clock minus its offset).
  const double tl = ls[0]["t"].get<double>() - 1000.0, tr = rs[0]["t"].get<double>() + 3.5;
  const double start = w.last.start_time_s();
  // A clock offset estimated from a probe round trip is uncertain by half that round trip (NTP's
  // bound); on a loaded machine that can exceed a control period, so each bound below adds it.
  const double ul = 0.5 * ls[0]["offset_rtt"].get<double>(), ur = 0.5 * rs[0]["offset_rtt"].get<double>();
  // Within one control period of the slower controller (+1 ms and the two clock uncertainties).
  EXPECT_LE(std::abs(tl - tr), 1.0 / 125 + 1e-3 + ul + ur)
      << "left " << tl - start << " s, right " << tr - start << " s, uncertainties " << ul << ", " << ur;
  // Each starts at its first tick at or after the common start time.
  EXPECT_GE(tl, start - 1e-3 - ul);
  EXPECT_LE(tl, start + 1.0 / 125 + 1e-3 + ul);
  EXPECT_GE(tr, start - 1e-3 - ur);
  EXPECT_LE(tr, start + 1.0 / 500 + 1e-3 + ur);
  // Their first setpoints carry the start time in their own clocks.
  EXPECT_NEAR(ls[0]["first_point_t"].get<double>() - 1000.0, start, 1e-3 + ul);
  EXPECT_NEAR(rs[0]["first_point_t"].get<double>() + 3.5, start, 1e-3 + ur);
  // The uncertainties themselves stay well below the 200 ms heartbeat limit.
  EXPECT_LT(ul, 0.1);
  EXPECT_LT(ur, 0.1);
}

TEST_F(ExecutionTest, BusyControllerIsRefusedAndStopDeceleratesWithinTheLimits) {
  SimProcess& sim = StartSim("left_arm", "left_arm", 500, 0.0);
  const v1::ExecuteRequest req = PathTo("left_arm", "ready", 0.5);
  v1::ExecuteResponse first;
  const std::string id = Submit(req, &first);
  ASSERT_FALSE(id.empty());
  // A second execution on the busy controller: refused, naming the controller and the holder.
  v1::ExecuteResponse second;
  const grpc::Status st = exec_->Execute(Ctx().get(), req, &second);
  EXPECT_EQ(st.error_code(), grpc::StatusCode::FAILED_PRECONDITION);
  EXPECT_NE(st.error_message().find("'left_arm' is busy with execution '" + id + "'"), std::string::npos)
      << st.error_message();
  // Stop in the middle of the motion.
  std::this_thread::sleep_until(std::chrono::steady_clock::time_point(
      std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(
          first.status().start_time_s() + 0.45 * first.status().duration_s()))));
  v1::StopRequest stop;
  stop.mutable_header()->set_request_id("stop-test");
  stop.set_execution_id(id);
  v1::StopResponse sr;
  const double asked = Now();
  ASSERT_TRUE(exec_->Stop(Ctx().get(), stop, &sr).ok());
  EXPECT_EQ(sr.status().state(), v1::ExecutionStatus::STOPPED);
  EXPECT_NE(sr.status().reason().find("stop-test"), std::string::npos);
  const Watched w = Watch(id);
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::STOPPED);
  EXPECT_TRUE(w.last.settled());
  EXPECT_GT(w.last.stop_end_time_s(), w.last.stop_start_time_s());
  sim.Stop();
  const Command c = EffectiveCommands(sim);
  ASSERT_GT(c.stop_from, 0.0);
  EXPECT_LE(c.stop_arrival - asked, kReactionBound);
  EXPECT_LT(c.stop_from, c.stop_arrival + 0.05);
  const auto joints = GroupJoints("left_arm");
  // The whole command stream, across the switch to the stop, within the limits.
  const auto [rv, ra] = LimitRatios(c, joints);
  EXPECT_LE(rv, 1.0 + 1e-6);
  EXPECT_LE(ra, 1.0 + 1e-6);
  // The stop itself ends at rest: the last two setpoints are equal, and it was moving before.
  ASSERT_GE(c.t.size(), 3u);
  const std::size_t n = c.t.size();
  double moved = 0.0;
  for (std::size_t j = 0; j < joints.size(); ++j) {
    EXPECT_NEAR((c.q[n - 1][j] - c.q[n - 2][j]) / (c.t[n - 1] - c.t[n - 2]), 0.0, 0.05);
    moved = std::max(moved, std::abs(c.q[n - 1][j] - NamedValues("ready", joints)[j]));
  }
  EXPECT_GT(moved, 0.05);  // stopped well before the goal
  // The simulator ends at the stop's last point: within 1e-4 rad (a tenth of the path tolerance),
  // since the server reports "settled" within its tolerance and the simulator may be ended one
  // tick before its last, nearly motionless, step (a few µrad at the stop's deceleration).
  const auto exit = sim.Events("exit");
  ASSERT_EQ(exit.size(), 1u);
  for (std::size_t j = 0; j < joints.size(); ++j)
    EXPECT_NEAR(exit[0]["q"][j].get<double>(), c.q.back()[j], 1e-4);
}

TEST_F(ExecutionTest, LostHeartbeatsAbortAndStopWithinTheBound) {
  SimProcess& sim = StartSim("left_arm", "left_arm", 125, 0.0, {"--drop-heartbeats-after", "0.3"});
  const std::string id = Submit(PathTo("left_arm", "ready", 0.5));
  const Watched w = Watch(id);
  sim.Stop();
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::ABORTED);
  EXPECT_NE(w.last.reason().find("no state for"), std::string::npos) << w.last.reason();
  // Server side: decided after the timeout, within the bound of the last state.
  const double decided = w.last.end_time_s() - w.last.last_state_time_s();
  EXPECT_GT(decided, 0.2);
  EXPECT_LE(decided, kReactionBound);
  // Simulator side: the stop arrived within the bound of the last state it sent.
  const auto fault = sim.Events("fault");
  ASSERT_EQ(fault.size(), 1u);
  const Command c = EffectiveCommands(sim);
  ASSERT_GT(c.stop_arrival, 0.0);
  const double reaction = c.stop_arrival - fault[0]["last_state_t"].get<double>();
  EXPECT_GT(reaction, 0.2);
  EXPECT_LE(reaction, kReactionBound) << "stop " << reaction << " s after the last heartbeat";
  const auto [rv, ra] = LimitRatios(c, GroupJoints("left_arm"));
  EXPECT_LE(rv, 1.0 + 1e-6);
  EXPECT_LE(ra, 1.0 + 1e-6);
}

TEST_F(ExecutionTest, DeviationAndLagAbortAndStopWithinTheBound) {
  for (const std::vector<std::string>& fault : std::vector<std::vector<std::string>>{
           {"--deviate-after", "0.3", "--deviate-rad", "0.02"}, {"--lag-after", "0.3", "--lag-ms", "50"}}) {
    SCOPED_TRACE(fault[0]);
    SimProcess& sim = StartSim("left_arm", "left_arm", 500, 0.0, fault);
    const std::string id = Submit(PathTo("left_arm", "ready", 0.5));
    const Watched w = Watch(id);
    sim.Stop();
    EXPECT_EQ(w.last.state(), v1::ExecutionStatus::ABORTED);
    EXPECT_NE(w.last.reason().find("deviates"), std::string::npos) << w.last.reason();
    EXPECT_NE(w.last.reason().find("path tolerance 0.001"), std::string::npos) << w.last.reason();
    const auto f = sim.Events("fault");
    ASSERT_EQ(f.size(), 1u);
    const Command c = EffectiveCommands(sim);
    ASSERT_GT(c.stop_arrival, 0.0);
    const double reaction = c.stop_arrival - f[0]["t"].get<double>();
    EXPECT_GE(reaction, 0.0);
    EXPECT_LE(reaction, kReactionBound);
    sims_.clear();
    WaitControllersGone();
  }
}

TEST_F(ExecutionTest, DisconnectAbortsWithinTheBound) {
  SimProcess& sim = StartSim("left_arm", "left_arm", 125, 0.0, {"--disconnect-after", "0.3"});
  const std::string id = Submit(PathTo("left_arm", "ready", 0.5));
  const Watched w = Watch(id);
  EXPECT_EQ(sim.Wait(), 0);  // it exits by itself
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::ABORTED);
  EXPECT_NE(w.last.reason().find("disconnected"), std::string::npos) << w.last.reason();
  const auto f = sim.Events("fault");
  ASSERT_EQ(f.size(), 1u);
  const double reaction = w.last.end_time_s() - f[0]["t"].get<double>();
  EXPECT_GE(reaction, 0.0);
  EXPECT_LE(reaction, kReactionBound);
  EXPECT_EQ(Controllers().controllers_size(), 0);
}

TEST_F(ExecutionTest, SimulatorWatchdogStopsWhenTheServerGoesSilent) {
  SimProcess& sim = StartSim("left_arm", "left_arm", 125, 0.0, {"--watchdog-ms", "100"});
  v1::ExecuteResponse resp;
  const std::string id = Submit(PathTo("left_arm", "ready", 0.5), &resp);
  // Freeze the server 0.3 s into the motion for 0.3 s: no setpoints, no keepalives.
  std::this_thread::sleep_until(
      std::chrono::steady_clock::time_point(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(resp.status().start_time_s() + 0.3))));
  ::kill(server_->pid(), SIGSTOP);
  std::this_thread::sleep_for(std::chrono::milliseconds(300));
  ::kill(server_->pid(), SIGCONT);
  const Watched w = Watch(id);
  sim.Stop();
  const auto wd = sim.Events("watchdog");
  ASSERT_EQ(wd.size(), 1u);
  const double silent = wd[0]["t"].get<double>() - wd[0]["last_heard"].get<double>();
  EXPECT_GT(silent, 0.1);
  EXPECT_LE(silent, 0.1 + 2.0 / 125);
  // The server, woken up, found the execution's heartbeats late or its controller stopped.
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::ABORTED) << w.last.reason();
}

TEST_F(ExecutionTest, SceneUpdateThatMakesTheRestCollideAborts) {
  SimProcess& sim = StartSim("left_arm", "left_arm", 125, 0.0);
  v1::ExecuteResponse resp;
  const std::string id = Submit(PathTo("left_arm", "ready", 0.3), &resp);
  ASSERT_FALSE(id.empty());
  // Where the left wrist will be at the goal.
  v1::ComputeFkRequest fk;
  const auto joints = GroupJoints("left_arm");
  const auto goal = NamedValues("ready", joints);
  for (std::size_t j = 0; j < joints.size(); ++j) {
    fk.mutable_state()->add_names(joints[j]);
    fk.mutable_state()->add_positions(goal[j]);
  }
  fk.add_links("left_wrist_3_link");
  v1::ComputeFkResponse fr;
  ASSERT_TRUE(robot_->ComputeFk(Ctx().get(), fk, &fr).ok());
  ASSERT_EQ(fr.poses_size(), 1);
  std::this_thread::sleep_until(
      std::chrono::steady_clock::time_point(std::chrono::duration_cast<std::chrono::steady_clock::duration>(
          std::chrono::duration<double>(resp.status().start_time_s() + 0.2))));
  v1::ApplySceneDiffRequest d;
  auto* add = d.add_changes()->mutable_add()->mutable_object();
  add->set_name("intruder");
  *add->mutable_pose()->mutable_position() = fr.poses(0).pose().position();
  add->add_shapes()->mutable_geometry()->mutable_sphere()->set_radius(0.08);
  v1::ApplySceneDiffResponse dr;
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), d, &dr).ok());
  const double applied = Now();
  const Watched w = Watch(id);
  sim.Stop();
  EXPECT_EQ(w.last.state(), v1::ExecutionStatus::ABORTED);
  EXPECT_NE(
      w.last.reason().find("scene version " + std::to_string(dr.version()) + ": the remaining path collides"),
      std::string::npos)
      << w.last.reason();
  EXPECT_EQ(w.last.scene_version(), dr.version());
  EXPECT_GT(w.last.stop_start_time_s(), 0.0);
  EXPECT_LE(w.last.end_time_s() - applied, kReactionBound);
  // Put the scene back for the other cases.
  v1::ApplySceneDiffRequest rm;
  rm.add_changes()->mutable_remove()->set_name("intruder");
  ASSERT_TRUE(scene_->ApplySceneDiff(Ctx().get(), rm, &dr).ok());
}

TEST_F(ExecutionTest, BadInputNamesTheField) {
  StartSim("left_arm", "left_arm", 125, 0.0);
  auto expect = [](const v1::ExecuteRequest& req, grpc::StatusCode code, const std::string& text) {
    v1::ExecuteResponse resp;
    const grpc::Status st = exec_->Execute(Ctx().get(), req, &resp);
    EXPECT_EQ(st.error_code(), code) << st.error_message();
    EXPECT_NE(st.error_message().find(text), std::string::npos) << st.error_message();
  };
  const v1::ExecuteRequest good = PathTo("left_arm", "ready", 1.0);
  v1::ExecuteRequest r = good;
  r.add_controllers("nobody");
  expect(r, grpc::StatusCode::NOT_FOUND, "controllers[0]: no connected controller 'nobody'");
  r = good;
  r.mutable_trajectory()->mutable_points(1)->set_positions(2, std::nan(""));
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "trajectory.points[1].positions[2]");
  r = good;
  r.mutable_trajectory()->set_joint_names(0, "no_such_joint");
  expect(r, grpc::StatusCode::NOT_FOUND, "trajectory.joint_names[0]");
  r = good;  // joint order swapped: still the same joints, positions follow the names
  r.mutable_trajectory()->mutable_joint_names()->SwapElements(0, 1);
  expect(r, grpc::StatusCode::FAILED_PRECONDITION, "start state");
  r = good;  // a joint the controller drives is missing
  r.mutable_trajectory()->mutable_joint_names()->RemoveLast();
  for (auto& p : *r.mutable_trajectory()->mutable_points()) p.mutable_positions()->RemoveLast();
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "drives joint 'left_wrist_3_joint'");
  r = good;
  r.set_path_tolerance(-1);
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "path_tolerance");
  r = good;
  r.set_start_time_s(1.0);  // long past on the server's clock
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "start_time_s");
  r = good;
  r.mutable_timing()->set_velocity_scaling(2.0);
  expect(r, grpc::StatusCode::INVALID_ARGUMENT, "timing.velocity_scaling");
  v1::GetExecutionRequest g;
  g.set_execution_id("exec-999999");
  v1::GetExecutionResponse gr;
  EXPECT_EQ(exec_->GetExecution(Ctx().get(), g, &gr).error_code(), grpc::StatusCode::NOT_FOUND);
  // A second controller with the same id, or the same joints: refused, it exits with 3.
  SimProcess twin(server_->address(), *dir_, "left_arm", {"--group", "left_arm"});
  EXPECT_EQ(twin.Wait(), 3);
  SimProcess overlap(server_->address(), *dir_, "left_arm_2", {"--group", "left_arm"});
  EXPECT_EQ(overlap.Wait(), 3);
  // Nothing was accepted.
  EXPECT_EQ(Controllers().controllers(0).execution_id(), "");
}

// `synergos execute` / `stop` / `controllers` as a subprocess: output and exit codes (docs/cli.md).
struct CliRun {
  int code = -1;
  std::string out;
};
CliRun RunCli(const std::string& address, const std::string& args) {
  const std::string cmd =
      std::string(SYNERGOS_CLI_PATH) + " --server " + address + " --no-progress " + args + " 2>&1";
  CliRun r;
  std::FILE* p = ::popen(cmd.c_str(), "r");
  if (p == nullptr) return r;
  char buf[512];
  while (std::fgets(buf, sizeof buf, p) != nullptr) r.out += buf;
  const int status = ::pclose(p);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

TEST_F(ExecutionTest, CliExecuteFollowsToTheEndWithDocumentedExitCodes) {
  StartSim("left_arm", "left_arm", 125, 0.0);
  CliRun r = RunCli(server_->address(), "controllers");
  EXPECT_EQ(r.code, 0);
  EXPECT_NE(r.out.find("left_arm: 6 joints at 125 Hz"), std::string::npos) << r.out;
  r = RunCli(server_->address(), "execute --group left_arm --goal ready");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("state:             SUCCEEDED"), std::string::npos) << r.out;
  // Refused: no such controller (3); a stop of an unknown execution (3).
  r = RunCli(server_->address(), "execute --group left_arm --goal home --controller nobody");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("controllers[0]"), std::string::npos) << r.out;
  r = RunCli(server_->address(), "stop exec-999999");
  EXPECT_EQ(r.code, 3) << r.out;
  // Accepted without waiting, then stopped: `execute --watch` exits 1 (STOPPED).
  r = RunCli(server_->address(),
             "execute --group left_arm --goal home --velocity-scaling 0.3 --no-wait --json");
  ASSERT_EQ(r.code, 0) << r.out;
  const json accepted = json::parse(r.out);
  const std::string id = accepted["execution_id"];
  // Busy: a second execution is refused (3).
  r = RunCli(server_->address(), "execute --group left_arm --goal home");
  EXPECT_EQ(r.code, 3) << r.out;
  EXPECT_NE(r.out.find("busy"), std::string::npos) << r.out;
  r = RunCli(server_->address(), "stop " + id);
  EXPECT_EQ(r.code, 0) << r.out;
  r = RunCli(server_->address(), "execute --watch " + id);
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_NE(r.out.find("STOPPED: stop requested"), std::string::npos) << r.out;
  // Usage error: nothing to execute (2).
  r = RunCli(server_->address(), "execute");
  EXPECT_EQ(r.code, 2) << r.out;
}

}  // namespace
}  // namespace synergos
