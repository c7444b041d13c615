// synergos-bench trajectory, the streaming part: stream jitter of Execution.Connect at 500 Hz on
// loopback (docs/performance.md, "Execution"). Starts the real synergosd, connects one controller
// client in this process (left arm, 500 Hz, following its setpoints exactly and reporting at its
// rate), runs a 3 s motion and records when every setpoint arrived. The server sends each setpoint
// when it comes within the look-ahead window (0.1 s) of its time, topping the window up every
// 1 ms tick: an ideal stream delivers every point exactly `lookahead` ahead of its time. The jitter
// is how much later than that a point arrived (the points of the first window, sent at once at the
// start, excluded); the baseline is the control period (2 ms), printed as a ratio.
#include <grpcpp/grpcpp.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <mutex>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "core/robot/robot_model.h"
#include "synergos/v1/execution.grpc.pb.h"
#include "tests/bench/bench.h"
#include "tests/bench/bench_server.h"

namespace synergos::bench {
namespace {

namespace v1 = synergos::v1;

double Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

double Percentile(std::vector<double> v, double p) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const std::size_t i =
      std::min(v.size() - 1, static_cast<std::size_t>(std::ceil(p * static_cast<double>(v.size())) - 1));
  return v[i];
}

}  // namespace

int RunStreamJitterBench(const std::vector<std::string>& args) {
  const double rate = 500.0, period = 1.0 / rate;
  // The robots folder as the suite takes it (argument, SYNERGOS_ROBOTS_DIR, ./robots), else the
  // source tree's.
  std::string robots = "robots";
  if (const char* env = std::getenv("SYNERGOS_ROBOTS_DIR")) robots = env;
  if (!args.empty()) robots = args[0];
  if (!std::ifstream(robots + "/madar/madar.urdf")) robots = SYNERGOS_BENCH_ROBOTS_DIR;
  const robot::RobotModelPtr model =
      robot::RobotModel::Load(robots + "/madar/madar.urdf", robots + "/madar/madar.groups.xml");
  std::vector<std::string> joints;
  for (int v : model->FindGroup("left_arm").variables)
    joints.push_back(model->variables()[static_cast<std::size_t>(v)].name);
  const Eigen::VectorXd home = model->HomeState();
  Eigen::VectorXd ready = home;
  const robot::NamedState& ns = model->FindNamedState("ready");
  model->SetGroupValues(model->FindGroup(ns.group), ns.values, ready);

  synergos::bench::SynergosdProcess server;
  auto channel = grpc::CreateChannel(server.address(), grpc::InsecureChannelCredentials());
  if (!channel->WaitForConnected(std::chrono::system_clock::now() + std::chrono::seconds(30))) {
    std::fprintf(stderr, "stream bench: cannot connect to synergosd\n");
    return 1;
  }
  auto stub = v1::Execution::NewStub(channel);
  grpc::ClientContext ctx;
  auto stream = stub->Connect(&ctx);
  v1::ControllerMessage reg;
  reg.mutable_register_()->set_controller_id("bench_left_arm");
  for (const auto& j : joints) reg.mutable_register_()->add_joint_names(j);
  reg.mutable_register_()->set_rate_hz(rate);
  stream->Write(reg);
  v1::ServerMessage m;
  if (!stream->Read(&m) || !m.has_registered()) {
    std::fprintf(stderr, "stream bench: registration refused\n");
    return 1;
  }
  const double lookahead = m.registered().lookahead_s();

  // Reader: arrival time of every trajectory setpoint; the controller follows them exactly.
  std::mutex mutex;
  std::vector<double> arrival_minus_due, point_times;
  std::vector<std::vector<double>> points_q;
  std::vector<double> batch_gaps;
  double last_batch = 0.0;
  bool done = false;
  std::string execution_id;
  std::thread reader([&] {
    v1::ServerMessage in;
    while (stream->Read(&in)) {
      const double now = Now();
      if (!in.has_setpoints()) continue;
      std::lock_guard<std::mutex> lock(mutex);
      if (in.setpoints().kind() == v1::SetpointBatch::STOP) {
        done = true;  // aborted: the status says why
        continue;
      }
      execution_id = in.setpoints().execution_id();
      if (last_batch > 0) batch_gaps.push_back(now - last_batch);
      last_batch = now;
      for (const auto& p : in.setpoints().points()) {
        arrival_minus_due.push_back(now - (p.time_s() - lookahead));
        point_times.push_back(p.time_s());
        points_q.emplace_back(p.positions().begin(), p.positions().end());
      }
      if (in.setpoints().final()) done = true;
    }
  });
  std::vector<double> q(joints.size());
  for (std::size_t j = 0; j < joints.size(); ++j) q[j] = home[model->FindVariable(joints[j])];
  auto send_state = [&](double t) {
    v1::ControllerMessage s;
    s.mutable_state()->set_time_s(t);
    std::lock_guard<std::mutex> lock(mutex);
    // Exact tracking: the latest setpoint at or before t.
    for (std::size_t k = point_times.size(); k-- > 0;) {
      if (point_times[k] <= t) {
        q = points_q[k];
        s.mutable_state()->set_next_index(static_cast<long>(k + 1));
        break;
      }
    }
    for (double v : q) s.mutable_state()->add_positions(v);
    s.mutable_state()->set_execution_id(execution_id);  // flow control counts on this execution
    return stream->Write(s);
  };
  // Report for a while before executing (fresh heartbeats), then execute at 500 Hz.
  const double give_up = Now() + 60.0;
  std::thread controller([&] {
    double next = Now();
    while (Now() < give_up) {
      next += period;
      std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, next - Now())));
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (done && (point_times.empty() || next > point_times.back() + 0.3)) break;
      }
      if (!send_state(next)) break;
    }
  });
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  v1::ExecuteRequest req;
  req.mutable_header()->set_request_id("bench-stream");
  for (const auto& j : joints) req.mutable_trajectory()->add_joint_names(j);
  auto* p0 = req.mutable_trajectory()->add_points();
  auto* p1 = req.mutable_trajectory()->add_points();
  for (const auto& j : joints) {
    p0->add_positions(home[model->FindVariable(j)]);
    p1->add_positions(ready[model->FindVariable(j)]);
  }
  req.set_path_tolerance(0.05);  // the client follows the latest setpoint, not the interpolation
  req.mutable_timing()->set_velocity_scaling(0.25);
  req.mutable_timing()->set_acceleration_scaling(0.25);
  v1::ExecuteResponse resp;
  grpc::ClientContext ectx;
  const grpc::Status st = stub->Execute(&ectx, req, &resp);
  if (!st.ok()) {
    std::fprintf(stderr, "stream bench: Execute: %s\n", st.error_message().c_str());
    ctx.TryCancel();
    controller.join();
    reader.join();
    return 1;
  }
  controller.join();
  // The final status.
  v1::GetExecutionRequest g;
  g.set_execution_id(resp.execution_id());
  v1::GetExecutionResponse gr;
  grpc::ClientContext gctx;
  stub->GetExecution(&gctx, g, &gr);
  stream->WritesDone();
  ctx.TryCancel();
  reader.join();

  // Steady state: the points after the first window (sent at once when the window opened).
  const double start = resp.status().start_time_s();
  std::vector<double> late;
  int late_points = 0;
  for (std::size_t k = 0; k < point_times.size(); ++k) {
    if (point_times[k] - start <= lookahead + 1e-9) continue;
    late.push_back(std::max(0.0, arrival_minus_due[k]));
  }
  for (std::size_t k = 0; k < point_times.size(); ++k) {
    if (arrival_minus_due[k] > lookahead) ++late_points;  // arrived after its own time
  }
  if (gr.status().state() != v1::ExecutionStatus::SUCCEEDED) {
    std::fprintf(stderr, "stream bench: the execution ended %s: %s\n",
                 v1::ExecutionStatus::State_Name(gr.status().state()).c_str(), gr.status().reason().c_str());
  }
  Metric("stream_500hz_succeeded", gr.status().state() == v1::ExecutionStatus::SUCCEEDED ? 1.0 : 0.0);
  Metric("stream_500hz_points", static_cast<double>(point_times.size()));
  Metric("stream_500hz_duration_s", resp.status().duration_s(), "s");
  Metric("stream_500hz_lookahead_ms", lookahead * 1e3, "ms");
  Metric("stream_500hz_jitter_p50_ms", Percentile(late, 0.5) * 1e3, "ms");
  Metric("stream_500hz_jitter_p99_ms", Percentile(late, 0.99) * 1e3, "ms");
  Metric("stream_500hz_jitter_max_ms", Percentile(late, 1.0) * 1e3, "ms");
  Metric("stream_500hz_jitter_p99_over_period_ratio", Percentile(late, 0.99) / period);
  Metric("stream_500hz_batch_gap_p99_ms", Percentile(batch_gaps, 0.99) * 1e3, "ms");
  Metric("stream_500hz_points_after_their_time", static_cast<double>(late_points));
  return 0;
}

// Also on its own, without the parameterisation part of the suite.
SYNERGOS_BENCH_SUITE("trajectory-stream",
                     "stream jitter of the Execution service at 500 Hz on loopback (part of "
                     "`trajectory`)",
                     RunStreamJitterBench);

}  // namespace synergos::bench
