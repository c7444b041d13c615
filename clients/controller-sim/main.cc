// synergos-controller-sim: a simulated joint controller for synergosd's Execution service
// (docs/execution.md, "The controller simulator"). It speaks only the public API: it connects,
// registers its joints and rate, keeps its clock offset estimated, follows the timed setpoints with a
// simple model, reports its state at its rate (the heartbeats), stops by itself when the stream goes
// silent (a watchdog, as UR's RTDE has) and can inject faults.
#include <grpcpp/grpcpp.h>
#include <signal.h>

#include <CLI/CLI.hpp>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <mutex>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "synergos/v1/execution.grpc.pb.h"
#include "synergos/v1/robot.grpc.pb.h"

namespace {

namespace v1 = synergos::v1;

std::atomic<bool> g_terminate{false};
void OnSignal(int) {
  g_terminate = true;
}

struct Options {
  std::string server = "127.0.0.1:50051";
  std::string id;
  std::string group;
  std::vector<std::string> joints;
  std::string initial = "home";
  std::string robot;
  double rate_hz = 125.0;
  int buffer = 0;
  double tau_ms = 0.0;
  double max_velocity = 0.0;  // 0: the robot's limits
  double watchdog_ms = 100.0;
  double clock_offset_s = 0.0;
  std::string log_file;
  double drop_heartbeats_after = -1.0;
  double lag_after = -1.0;
  double lag_ms = 100.0;
  double deviate_after = -1.0;
  double deviate_rad = 0.05;
  double disconnect_after = -1.0;
  double exit_after = 0.0;
  bool quiet = false;
};

const char* kDescription =
    "synergos-controller-sim: a simulated joint controller for synergosd's Execution service.\n"
    "\n"
    "It opens Execution.Connect, registers its joints (--group or --joints) at its rate (--rate), then\n"
    "every control period (1/rate s, on its own clock):\n"
    "  - follows the timed setpoints it has received: the setpoint is interpolated at the tick's time\n"
    "    (cubic Hermite between setpoints) and the joints move there; with --tau-ms the tracking error\n"
    "    decays as a first-order lag; steps are limited by the joints' velocity limits;\n"
    "  - reports its state (positions, velocities, the next setpoint index: flow control) - these\n"
    "    are its heartbeats, the server aborts an execution when they stop for more than 0.2 s;\n"
    "  - watchdog: if nothing (setpoints or keepalive) came from the server for --watchdog-ms while\n"
    "    it is following setpoints, it drops them and decelerates to rest by itself (like UR RTDE).\n"
    "Its clock is the host's monotonic clock plus --clock-offset; it estimates its offset to the\n"
    "server's clock by probe round trips (NTP's formula) and reports it.\n"
    "\n"
    "Fault injection (times are seconds after it starts following its first execution):\n"
    "  --drop-heartbeats-after S  stop sending states (keeps moving and reading)\n"
    "  --lag-after S --lag-ms L   follow the setpoints L ms late from then on\n"
    "  --deviate-after S --deviate-rad D  push the first joint D rad off the setpoint once\n"
    "  --disconnect-after S       end the stream and exit\n"
    "\n"
    "--log FILE writes one JSON object per line: every setpoint batch received (with its points), the\n"
    "start of each execution, the faults injected, watchdog stops, the last state sent.";

class Logger {
 public:
  explicit Logger(const std::string& path) {
    if (!path.empty()) file_ = std::fopen(path.c_str(), "w");
  }
  ~Logger() {
    if (file_ != nullptr) std::fclose(file_);
  }
  bool enabled() const { return file_ != nullptr; }
  void Line(const std::string& json) {
    if (file_ == nullptr) return;
    std::lock_guard<std::mutex> lock(mutex_);
    std::fputs(json.c_str(), file_);
    std::fputc('\n', file_);
    std::fflush(file_);
  }

 private:
  std::FILE* file_ = nullptr;
  std::mutex mutex_;
};

std::string Num(double v) {
  char buf[40];
  std::snprintf(buf, sizeof buf, "%.17g", v);  // exact: the tests take finite differences
  return buf;
}

std::string Array(const std::vector<double>& v) {
  std::string s = "[";
  for (std::size_t i = 0; i < v.size(); ++i) s += (i ? "," : "") + Num(v[i]);
  return s + "]";
}

struct Point {
  double time = 0.0;
  long index = 0;
  std::vector<double> q, v;
};

// Cubic Hermite between a and b at t.
void Hermite(const Point& a, const Point& b, double t, std::vector<double>& q, std::vector<double>& v) {
  const double h = b.time - a.time;
  const double s = h > 0 ? std::clamp((t - a.time) / h, 0.0, 1.0) : 1.0;
  const double s2 = s * s, s3 = s2 * s;
  const double h00 = 2 * s3 - 3 * s2 + 1, h10 = s3 - 2 * s2 + s, h01 = -2 * s3 + 3 * s2, h11 = s3 - s2;
  const double d00 = 6 * s2 - 6 * s, d10 = 3 * s2 - 4 * s + 1, d01 = -6 * s2 + 6 * s, d11 = 3 * s2 - 2 * s;
  q.resize(a.q.size());
  v.resize(a.q.size());
  for (std::size_t j = 0; j < a.q.size(); ++j) {
    if (h <= 0) {
      q[j] = b.q[j];
      v[j] = b.v[j];
      continue;
    }
    q[j] = h00 * a.q[j] + h10 * h * a.v[j] + h01 * b.q[j] + h11 * h * b.v[j];
    v[j] = (d00 * a.q[j] + d01 * b.q[j]) / h + d10 * a.v[j] + d11 * b.v[j];
  }
}

double MonotonicNow() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

class Simulator {
 public:
  Simulator(Options o, std::vector<std::string> joints, std::vector<double> q0, std::vector<double> vmax,
            std::vector<double> amax, std::shared_ptr<grpc::Channel> channel)
      : o_(std::move(o)),
        joints_(std::move(joints)),
        q_(std::move(q0)),
        vmax_(std::move(vmax)),
        amax_(std::move(amax)),
        stub_(v1::Execution::NewStub(channel)),
        log_(o_.log_file) {
    v_.assign(q_.size(), 0.0);
  }

  double Clock() const { return MonotonicNow() + o_.clock_offset_s; }

  int Run() {
    stream_ = stub_->Connect(&context_);
    v1::ControllerMessage reg;
    auto* r = reg.mutable_register_();
    r->mutable_header()->set_request_id("sim-" + o_.id);
    r->set_controller_id(o_.id);
    r->set_robot(o_.robot);
    for (const auto& j : joints_) r->add_joint_names(j);
    r->set_rate_hz(o_.rate_hz);
    r->set_buffer_capacity(o_.buffer);
    r->set_clock_offset_s(o_.clock_offset_s);  // a first guess; probes refine it
    if (!stream_->Write(reg)) return Finish("the server closed the stream at registration");
    v1::ServerMessage first;
    if (!stream_->Read(&first) || !first.has_registered()) return Finish("registration refused");
    last_heard_ = Clock();
    if (!o_.quiet) {
      std::cerr << "synergos-controller-sim: '" << o_.id << "' registered (" << joints_.size()
                << " joints at " << o_.rate_hz << " Hz)\n";
    }
    std::thread reader([this] { ReadLoop(); });
    ControlLoop();
    context_.TryCancel();
    reader.join();
    return Finish(disconnected_by_fault_ ? "" : "done");
  }

 private:
  int Finish(const std::string& what) {
    if (stream_) {
      stream_->WritesDone();
      const grpc::Status status = stream_->Finish();
      if (!status.ok() && !disconnected_by_fault_ && !g_terminate &&
          status.error_code() != grpc::StatusCode::CANCELLED) {
        std::cerr << "synergos-controller-sim: " << what << ": " << status.error_message() << " (code "
                  << status.error_code() << ")\n";
        return 3;
      }
    }
    return 0;
  }

  void Probe() {
    v1::ControllerMessage m;
    m.mutable_clock_probe()->set_controller_time_s(Clock());
    Write(m);
  }

  bool Write(const v1::ControllerMessage& m) {
    std::lock_guard<std::mutex> lock(write_mutex_);
    return stream_->Write(m);
  }

  void ReadLoop() {
    v1::ServerMessage m;
    while (stream_->Read(&m)) {
      const double now = Clock();
      std::lock_guard<std::mutex> lock(mutex_);
      last_heard_ = now;
      if (m.has_clock_echo()) {
        const double t1 = m.clock_echo().controller_time_s(), t2 = m.clock_echo().server_time_s();
        const double rtt = now - t1;
        if (rtt < best_rtt_ * 1.5 || !offset_known_) {
          best_rtt_ = std::min(best_rtt_, rtt);
          offset_ = 0.5 * (t1 + now) - t2;
          offset_known_ = true;
          offset_dirty_ = true;
          offset_rtt_ = rtt;
        }
      } else if (m.has_setpoints()) {
        OnBatch(m.setpoints(), now);
      }
    }
    stream_closed_ = true;
  }

  void OnBatch(const v1::SetpointBatch& b, double now) {
    std::vector<Point> points;
    for (const auto& sp : b.points()) {
      Point p;
      p.time = sp.time_s();
      p.index = b.first_index() + static_cast<long>(points.size());
      p.q.assign(sp.positions().begin(), sp.positions().end());
      p.v.assign(sp.velocities().begin(), sp.velocities().end());
      if (p.q.size() != q_.size() || p.v.size() != q_.size()) return;  // malformed: ignored
      points.push_back(std::move(p));
    }
    if (log_.enabled()) {
      std::string times, pos;
      std::ostringstream s;
      s << "{\"ev\":\"batch\",\"exec\":\"" << b.execution_id() << "\",\"kind\":\""
        << (b.kind() == v1::SetpointBatch::STOP ? "stop" : "trajectory")
        << "\",\"first_index\":" << b.first_index() << ",\"final\":" << (b.final() ? "true" : "false")
        << ",\"arrival\":" << Num(now) << ",\"points\":[";
      for (std::size_t i = 0; i < points.size(); ++i) {
        s << (i ? "," : "") << "{\"t\":" << Num(points[i].time) << ",\"q\":" << Array(points[i].q)
          << ",\"v\":" << Array(points[i].v) << "}";
      }
      s << "]}";
      log_.Line(s.str());
    }
    if (b.execution_id() != execution_) {
      execution_ = b.execution_id();
      queue_.clear();
      started_ = false;
      final_received_ = false;
    }
    if (b.final()) final_received_ = true;
    if (b.kind() == v1::SetpointBatch::STOP) {
      const double from = points.empty() ? -1e300 : points.front().time;
      while (!queue_.empty() && queue_.back().time >= from) queue_.pop_back();
      // Indices of a stop restart at 0: keep reporting progress on the trajectory's numbering.
      long base = queue_.empty() ? next_index_ : queue_.back().index + 1;
      for (auto& p : points) p.index = base++;
    }
    for (auto& p : points) {
      if (!queue_.empty() && p.time <= queue_.back().time) continue;  // not increasing: ignored
      queue_.push_back(std::move(p));
    }
    if (watchdog_stopped_ && b.kind() == v1::SetpointBatch::TRAJECTORY && b.first_index() == 0)
      watchdog_stopped_ = false;
  }

  void ControlLoop() {
    const double period = 1.0 / o_.rate_hz;
    const double watchdog = o_.watchdog_ms / 1000.0;
    const double tau = o_.tau_ms / 1000.0;
    double next_tick = Clock();
    double next_probe = next_tick;
    int probes = 0;
    const double begin = next_tick;
    std::vector<double> sp, spv, prev_sp = q_, err(q_.size(), 0.0);
    bool dropping = false, deviated = false, lagging = false;
    double last_state_sent = 0.0;
    double prev_t = next_tick;
    while (!g_terminate && !stream_closed_) {
      next_tick += period;
      double now = Clock();
      if (next_tick < now - period) next_tick = now;  // far behind (stalled): skip ahead
      std::this_thread::sleep_for(std::chrono::duration<double>(std::max(0.0, next_tick - now)));
      const double t = next_tick;
      // The time since the last tick: one period, or more when this process was not scheduled in
      // time (a loaded machine): the joints may move for that long.
      const double dt = std::max(period, t - prev_t);
      prev_t = t;
      if (o_.exit_after > 0 && t - begin > o_.exit_after) break;
      if (now >= next_probe) {
        Probe();
        next_probe = now + (++probes < 10 ? 0.01 : 1.0);
      }
      std::unique_lock<std::mutex> lock(mutex_);
      if (offset_dirty_) {
        offset_dirty_ = false;
        v1::ControllerMessage m;
        m.mutable_clock_offset()->set_clock_offset_s(offset_);
        m.mutable_clock_offset()->set_round_trip_s(offset_rtt_);
        lock.unlock();
        Write(m);
        lock.lock();
      }
      // Faults, timed from the start of the first execution.
      const double since = first_start_ < 0 ? -1.0 : t - first_start_;
      if (since >= 0) {
        if (!dropping && o_.drop_heartbeats_after >= 0 && since >= o_.drop_heartbeats_after) {
          dropping = true;
          log_.Line("{\"ev\":\"fault\",\"kind\":\"drop_heartbeats\",\"t\":" + Num(t) +
                    ",\"last_state_t\":" + Num(last_state_sent) + "}");
        }
        if (!lagging && o_.lag_after >= 0 && since >= o_.lag_after) {
          lagging = true;
          log_.Line("{\"ev\":\"fault\",\"kind\":\"lag\",\"t\":" + Num(t) +
                    ",\"lag_s\":" + Num(o_.lag_ms / 1000) + "}");
        }
        if (!deviated && o_.deviate_after >= 0 && since >= o_.deviate_after) {
          deviated = true;
          q_[0] += o_.deviate_rad;
          log_.Line("{\"ev\":\"fault\",\"kind\":\"deviate\",\"t\":" + Num(t) +
                    ",\"rad\":" + Num(o_.deviate_rad) + "}");
        }
        if (o_.disconnect_after >= 0 && since >= o_.disconnect_after) {
          log_.Line("{\"ev\":\"fault\",\"kind\":\"disconnect\",\"t\":" + Num(t) + "}");
          disconnected_by_fault_ = true;
          break;
        }
      }
      // Watchdog: following setpoints and the server silent for too long.
      // Following: an execution whose last setpoint has not been received and reached yet.
      const bool following = !execution_.empty() && !watchdog_stopped_ &&
                             !(final_received_ && (queue_.empty() || t > queue_.back().time));
      if (following && !watchdog_stopped_ && t - last_heard_ > watchdog) {
        watchdog_stopped_ = true;
        queue_.clear();
        log_.Line("{\"ev\":\"watchdog\",\"t\":" + Num(t) + ",\"last_heard\":" + Num(last_heard_) + "}");
      }
      // The setpoint at t (t - lag when lagging).
      const double ts = lagging ? t - o_.lag_ms / 1000.0 : t;
      bool have = false;
      if (!queue_.empty() && !watchdog_stopped_) {
        while (queue_.size() >= 2 && queue_[1].time <= ts) queue_.pop_front();
        if (ts >= queue_.front().time) {
          have = true;
          if (!started_) {
            started_ = true;
            if (first_start_ < 0) first_start_ = t;
            log_.Line("{\"ev\":\"start\",\"exec\":\"" + execution_ + "\",\"t\":" + Num(t) +
                      ",\"first_point_t\":" + Num(queue_.front().time) + ",\"offset\":" + Num(offset_) +
                      ",\"offset_rtt\":" + Num(offset_rtt_) + "}");
          }
          if (queue_.size() >= 2) {
            Hermite(queue_[0], queue_[1], ts, sp, spv);
            next_index_ = queue_[1].index;
          } else {
            sp = queue_[0].q;
            spv.assign(q_.size(), 0.0);
            next_index_ = queue_[0].index + 1;
          }
        }
      }
      // The model.
      for (std::size_t j = 0; j < q_.size(); ++j) {
        double step;
        if (have) {
          const double alpha = tau > 0 ? std::exp(-dt / tau) : 0.0;
          const double desired = sp[j] + (q_[j] - prev_sp[j]) * alpha;
          step = desired - q_[j];
        } else if (watchdog_stopped_) {
          // Decelerate to rest at the joint's acceleration limit.
          const double dv = amax_[j] * dt;
          const double vnew = std::abs(v_[j]) <= dv ? 0.0 : v_[j] - std::copysign(dv, v_[j]);
          step = vnew * dt;
        } else {
          step = 0.0;
        }
        // NOTE: 1e-9 of slack, so that a setpoint stream exactly at the limit is followed exactly.
        const double vlim = (o_.max_velocity > 0 ? o_.max_velocity : vmax_[j]) * dt * (1.0 + 1e-9);
        step = std::clamp(step, -vlim, vlim);
        q_[j] += step;
        v_[j] = step / dt;
        if (have)
          prev_sp[j] = sp[j];
        else
          prev_sp[j] = q_[j];
      }
      const std::string exec = execution_;
      const long next_index = next_index_;
      const v1::ControllerState::Mode mode = watchdog_stopped_ ? v1::ControllerState::WATCHDOG_STOP
                                             : have            ? v1::ControllerState::FOLLOWING
                                                               : v1::ControllerState::IDLE;
      lock.unlock();
      if (!dropping) {
        v1::ControllerMessage m;
        auto* s = m.mutable_state();
        s->set_time_s(t);
        for (std::size_t j = 0; j < q_.size(); ++j) {
          s->add_positions(q_[j]);
          s->add_velocities(v_[j]);
        }
        s->set_execution_id(exec);
        s->set_next_index(next_index);
        s->set_mode(mode);
        if (!Write(m)) break;
        last_state_sent = t;
      }
    }
    log_.Line("{\"ev\":\"exit\",\"t\":" + Num(Clock()) + ",\"last_state_t\":" + Num(last_state_sent) +
              ",\"q\":" + Array(q_) + "}");
  }

  Options o_;
  std::vector<std::string> joints_;
  std::vector<double> q_, v_, vmax_, amax_;
  std::unique_ptr<v1::Execution::Stub> stub_;
  grpc::ClientContext context_;
  std::unique_ptr<grpc::ClientReaderWriter<v1::ControllerMessage, v1::ServerMessage>> stream_;
  Logger log_;
  std::mutex mutex_, write_mutex_;
  std::deque<Point> queue_;
  std::string execution_;
  long next_index_ = 0;
  bool started_ = false;
  bool final_received_ = false;
  double first_start_ = -1.0;
  double last_heard_ = 0.0;
  bool watchdog_stopped_ = false;
  double offset_ = 0.0, offset_rtt_ = 0.0, best_rtt_ = 1e9;
  bool offset_known_ = false, offset_dirty_ = false;
  std::atomic<bool> stream_closed_{false};
  bool disconnected_by_fault_ = false;
};

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream in(s);
  std::string item;
  while (std::getline(in, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{kDescription, "synergos-controller-sim"};
  app.add_option("--server", o.server, "synergosd address HOST:PORT (default 127.0.0.1:50051)")
      ->envname("SYNERGOS_SERVER");
  app.add_option("--id", o.id, "controller id, e.g. left_arm (required)")->required();
  std::string joints;
  app.add_option("--group", o.group,
                 "drive the joints of this planning group (Robot.GetGroup), e.g. left_arm");
  app.add_option("--joints", joints, "or drive these joints: comma-separated robot joint names");
  app.add_option("--robot", o.robot, "robot name (default: the server's default robot)");
  app.add_option("--initial", o.initial,
                 "initial positions: a named state of the robot (Robot.GetNamedState; default home) or "
                 "comma-separated values");
  app.add_option("--rate", o.rate_hz, "control rate, Hz (default 125; UR e-Series 500)")
      ->check(CLI::Range(1.0, 10000.0));
  app.add_option("--buffer", o.buffer,
                 "setpoint buffer capacity sent at registration (default 0: the server's 1000)");
  app.add_option("--tau-ms", o.tau_ms,
                 "first-order lag of the tracking error, ms (default 0: exact tracking)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--max-velocity", o.max_velocity, "step limit, rad/s (default 0: each joint's limit)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--watchdog-ms", o.watchdog_ms,
                 "stop by itself after this long without a server message, ms (default 100)")
      ->check(CLI::PositiveNumber);
  app.add_option("--clock-offset", o.clock_offset_s,
                 "simulated clock offset: own clock = host monotonic + this, s (default 0)");
  app.add_option("--log", o.log_file, "JSON-lines log of batches, starts, faults and the exit");
  app.add_option("--drop-heartbeats-after", o.drop_heartbeats_after,
                 "fault: stop sending states S s into the first execution");
  app.add_option("--lag-after", o.lag_after, "fault: follow --lag-ms late from S s into the first execution");
  app.add_option("--lag-ms", o.lag_ms, "lag of --lag-after, ms (default 100)")->check(CLI::PositiveNumber);
  app.add_option("--deviate-after", o.deviate_after,
                 "fault: push the first joint --deviate-rad off S s into the first execution");
  app.add_option("--deviate-rad", o.deviate_rad, "offset of --deviate-after, rad (default 0.05)");
  app.add_option("--disconnect-after", o.disconnect_after,
                 "fault: end the stream S s into the first execution and exit");
  app.add_option("--exit-after", o.exit_after,
                 "exit after this many seconds (default 0: run until SIGINT/SIGTERM)");
  app.add_flag("-q,--quiet", o.quiet, "no messages on stderr except errors");
  app.footer(
      "Exit codes: 0 done (signal, --exit-after, --disconnect-after), 2 bad usage, 3 refused or lost "
      "connection.\n"
      "Examples:\n"
      "  synergos-controller-sim --id left_arm --group left_arm --rate 125 &\n"
      "  synergos-controller-sim --id right_arm --group right_arm --rate 500 --clock-offset 12.5 &\n"
      "  synergos execute --group arms --goal ready        # both arms start together\n"
      "  synergos-controller-sim --id left_arm --group left_arm --drop-heartbeats-after 0.5 --log sim.jsonl\n"
      "docs/execution.md describes the protocol and the faults.");
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  if (o.group.empty() == joints.empty()) {
    std::cerr << "synergos-controller-sim: give exactly one of --group and --joints (see --help)\n";
    return 2;
  }
  ::signal(SIGINT, OnSignal);
  ::signal(SIGTERM, OnSignal);
  auto channel = grpc::CreateChannel(o.server, grpc::InsecureChannelCredentials());
  auto robot = v1::Robot::NewStub(channel);
  auto context = [] {
    auto ctx = std::make_unique<grpc::ClientContext>();
    ctx->set_deadline(std::chrono::system_clock::now() + std::chrono::seconds(10));
    ctx->set_wait_for_ready(true);
    return ctx;
  };
  // Joint names and limits: the group's, or each named joint's from the robot description.
  std::vector<std::string> names;
  std::vector<double> vmax, amax;
  {
    v1::GetRobotRequest req;
    req.set_robot(o.robot);
    v1::GetRobotResponse resp;
    auto ctx = context();
    const grpc::Status st = robot->GetRobot(ctx.get(), req, &resp);
    if (!st.ok()) {
      std::cerr << "synergos-controller-sim: Robot.GetRobot: " << st.error_message() << "\n";
      return 3;
    }
    if (!o.group.empty()) {
      v1::GetGroupRequest g;
      g.set_robot(o.robot);
      g.set_group(o.group);
      v1::GetGroupResponse gr;
      auto gctx = context();
      const grpc::Status gs = robot->GetGroup(gctx.get(), g, &gr);
      if (!gs.ok()) {
        std::cerr << "synergos-controller-sim: --group: " << gs.error_message() << "\n";
        return 3;
      }
      names.assign(gr.group().joint_names().begin(), gr.group().joint_names().end());
    } else {
      names = Split(joints);
    }
    for (const std::string& n : names) {
      const auto& vars = resp.variables();
      const auto it =
          std::find_if(vars.begin(), vars.end(), [&](const v1::VariableInfo& v) { return v.name() == n; });
      if (it == vars.end()) {
        std::cerr << "synergos-controller-sim: --joints: the robot has no joint '" << n << "'\n";
        return 2;
      }
      vmax.push_back(it->max_velocity());
      amax.push_back(it->max_acceleration());
    }
  }
  // Initial positions.
  std::vector<double> q0;
  if (o.initial.find_first_of("0123456789") == 0 || o.initial[0] == '-' || o.initial[0] == '.') {
    for (const std::string& s : Split(o.initial)) q0.push_back(std::stod(s));
    if (q0.size() != names.size()) {
      std::cerr << "synergos-controller-sim: --initial: expected " << names.size() << " values, got "
                << q0.size() << "\n";
      return 2;
    }
  } else {
    v1::GetNamedStateRequest req;
    req.set_robot(o.robot);
    req.set_name(o.initial);
    v1::GetNamedStateResponse resp;
    auto ctx = context();
    const grpc::Status st = robot->GetNamedState(ctx.get(), req, &resp);
    if (!st.ok()) {
      std::cerr << "synergos-controller-sim: --initial: " << st.error_message() << "\n";
      return 3;
    }
    const auto& full = resp.full_state();
    for (const std::string& n : names) {
      const auto it = std::find(full.names().begin(), full.names().end(), n);
      q0.push_back(it == full.names().end() ? 0.0
                                            : full.positions(static_cast<int>(it - full.names().begin())));
    }
  }
  Simulator sim(o, names, q0, vmax, amax, channel);
  return sim.Run();
}
