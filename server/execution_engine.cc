#include "server/execution_engine.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <set>

#include "core/common/error.h"
#include "core/common/log.h"
#include "core/execution/start_sync.h"
#include "core/execution/timed_trajectory.h"
#include "core/trajectory/validate.h"
#include "server/execution_streams.h"
#include "server/services.h"

namespace synergos::server {
namespace {

constexpr std::size_t kHistory = 256;  // executions kept for GetExecution
constexpr std::size_t kMaxBatchPoints = 256;
constexpr int kDefaultBufferCapacity = 1000;

bool ValidControllerId(const std::string& id) {
  if (id.empty() || id.size() > 64) return false;
  for (const char ch : id) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '.' || ch == '_' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

std::string Fmt(const char* format, double a) {
  char buf[64];
  std::snprintf(buf, sizeof buf, format, a);
  return buf;
}

v1::ExecutionStatus::State ToProto(execution::ExecutionState s) {
  switch (s) {
    case execution::ExecutionState::kQueued:
      return v1::ExecutionStatus::QUEUED;
    case execution::ExecutionState::kRunning:
      return v1::ExecutionStatus::RUNNING;
    case execution::ExecutionState::kSucceeded:
      return v1::ExecutionStatus::SUCCEEDED;
    case execution::ExecutionState::kAborted:
      return v1::ExecutionStatus::ABORTED;
    case execution::ExecutionState::kStopped:
      return v1::ExecutionStatus::STOPPED;
  }
  return v1::ExecutionStatus::STATE_UNSPECIFIED;
}

void ToSetpoint(const trajectory::TrajectoryPoint& p, double time, v1::Setpoint* out) {
  out->set_time_s(time);
  for (Eigen::Index j = 0; j < p.position.size(); ++j) {
    out->add_positions(p.position[j]);
    out->add_velocities(p.velocity[j]);
    out->add_accelerations(p.acceleration[j]);
  }
}

}  // namespace

ExecutionEngine::ExecutionEngine(ServerState& state, ExecutionTiming timing)
    : state_(state), timing_(timing), thread_([this] { Loop(); }) {}

ExecutionEngine::~ExecutionEngine() {
  Shutdown();
}

double ExecutionEngine::Now() {
  return std::chrono::duration<double>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

void ExecutionEngine::Shutdown() {
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (stopping_) return;
    stopping_ = true;
    const double now = Now();
    for (auto& [id, e] : executions_) {
      if (!e->machine.terminal()) EndWithStop(*e, now, "the server is shutting down", false);
      Stream(*e, now);
      for (WatchStream* w : e->watchers) {
        v1::ExecutionEvent event;
        FillStatus(*e, now, event.mutable_status());
        w->Push(std::move(event), true);
        w->Release();
      }
      e->watchers.clear();
    }
    for (ControllerStream* s : streams_) {
      s->End(grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down"));
      s->Release();
    }
    streams_.clear();
    controllers_.clear();
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
  // Re-checks running on the scheduler hold the engine: wait for them (they are bounded).
  while (rechecks_->load() > 0) std::this_thread::sleep_for(std::chrono::milliseconds(1));
}

// ------------------------------------------------------------------------------ streams

void ExecutionEngine::AddStream(ControllerStream* stream) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) {
    stream->End(grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down"));
    stream->Release();
    return;
  }
  streams_.push_back(stream);
}

grpc::Status ExecutionEngine::Register(ControllerStream* stream, const v1::Register& reg,
                                       const std::string& request_id) {
  auto refuse = [](grpc::StatusCode code, const std::string& message) { return grpc::Status(code, message); };
  if (!ValidControllerId(reg.controller_id())) {
    return refuse(grpc::StatusCode::INVALID_ARGUMENT,
                  "register.controller_id: expected 1 to 64 characters of [A-Za-z0-9._-], got '" +
                      reg.controller_id().substr(0, 80) + "'");
  }
  if (!(reg.rate_hz() >= 1.0 && reg.rate_hz() <= 10000.0)) {
    return refuse(grpc::StatusCode::INVALID_ARGUMENT,
                  "register.rate_hz: expected a rate in [1, 10000] Hz, got " + std::to_string(reg.rate_hz()));
  }
  if (reg.buffer_capacity() != 0 && reg.buffer_capacity() < 2) {
    return refuse(grpc::StatusCode::INVALID_ARGUMENT,
                  "register.buffer_capacity: expected >= 2 (or 0 for 1000), got " +
                      std::to_string(reg.buffer_capacity()));
  }
  if (!std::isfinite(reg.clock_offset_s())) {
    return refuse(grpc::StatusCode::INVALID_ARGUMENT, "register.clock_offset_s: expected a finite offset");
  }
  if (reg.joint_names_size() == 0) {
    return refuse(grpc::StatusCode::INVALID_ARGUMENT, "register.joint_names: expected at least one joint");
  }
  std::vector<trajectory::TrajectoryJoint> joints;
  std::string robot_name;
  try {
    const RobotEntry& robot = state_.Robot(reg.robot());
    robot_name = robot.model->name();
    std::vector<std::string> names(reg.joint_names().begin(), reg.joint_names().end());
    std::set<std::string> seen;
    for (int i = 0; i < reg.joint_names_size(); ++i) {
      const std::string field = "register.joint_names[" + std::to_string(i) + "]";
      if (!seen.insert(names[static_cast<std::size_t>(i)]).second) {
        return refuse(grpc::StatusCode::INVALID_ARGUMENT,
                      field + ": joint '" + names[static_cast<std::size_t>(i)] + "' is given twice");
      }
      try {
        robot.model->FindVariable(names[static_cast<std::size_t>(i)]);
      } catch (const NotFound& e) {
        return refuse(grpc::StatusCode::NOT_FOUND, field + ": " + e.what());
      }
    }
    joints = trajectory::JointsFromModel(*robot.model, names);
  } catch (const NotFound& e) {
    return refuse(grpc::StatusCode::NOT_FOUND, std::string("register.robot: ") + e.what());
  }

  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) return refuse(grpc::StatusCode::UNAVAILABLE, "the server is shutting down");
  if (controllers_.count(reg.controller_id()) != 0) {
    return refuse(grpc::StatusCode::ALREADY_EXISTS,
                  "register.controller_id: a controller '" + reg.controller_id() + "' is already connected");
  }
  for (const auto& [id, c] : controllers_) {
    if (c.robot != robot_name) continue;
    for (const auto& j : c.joints) {
      for (int i = 0; i < reg.joint_names_size(); ++i) {
        if (j.name == reg.joint_names(i)) {
          return refuse(grpc::StatusCode::FAILED_PRECONDITION,
                        "register.joint_names[" + std::to_string(i) + "]: joint '" + j.name +
                            "' is driven by the connected controller '" + id + "'");
        }
      }
    }
  }
  Controller c;
  c.id = reg.controller_id();
  c.robot = robot_name;
  c.joints = std::move(joints);
  c.rate_hz = reg.rate_hz();
  c.buffer_capacity = reg.buffer_capacity() == 0 ? kDefaultBufferCapacity : reg.buffer_capacity();
  c.clock_offset = reg.clock_offset_s();
  c.heartbeat = execution::HeartbeatMonitor(timing_.heartbeat_timeout_s);
  c.stream = stream;
  const double now = Now();
  c.last_sent = now;
  v1::ServerMessage m;
  auto* r = m.mutable_registered();
  r->mutable_header()->set_request_id(request_id);
  r->mutable_header()->set_server_version(SYNERGOS_VERSION);
  r->set_server_time_s(now);
  r->set_heartbeat_timeout_s(timing_.heartbeat_timeout_s);
  r->set_lookahead_s(timing_.lookahead_s);
  r->set_keepalive_period_s(timing_.keepalive_period_s);
  stream->Send(std::move(m));
  log::Info("[" + request_id + "] controller '" + c.id + "' registered: " + std::to_string(c.joints.size()) +
            " joints at " + Fmt("%g", c.rate_hz) + " Hz");
  controllers_.emplace(c.id, std::move(c));
  wake_.notify_all();
  return grpc::Status::OK;
}

ExecutionEngine::Controller* ExecutionEngine::FindByStream(ControllerStream* stream) {
  for (auto& [id, c] : controllers_) {
    if (c.stream == stream) return &c;
  }
  return nullptr;
}

void ExecutionEngine::OnMessage(ControllerStream* stream, const v1::ControllerMessage& message) {
  std::lock_guard<std::mutex> lock(mutex_);
  Controller* c = FindByStream(stream);
  if (c == nullptr) return;
  const double now = Now();
  switch (message.message_case()) {
    case v1::ControllerMessage::kClockProbe: {
      v1::ServerMessage m;
      m.mutable_clock_echo()->set_controller_time_s(message.clock_probe().controller_time_s());
      m.mutable_clock_echo()->set_server_time_s(now);
      Send(*c, std::move(m), now);
      break;
    }
    case v1::ControllerMessage::kClockOffset:
      if (std::isfinite(message.clock_offset().clock_offset_s())) {
        c->clock_offset = message.clock_offset().clock_offset_s();
        const double rtt = message.clock_offset().round_trip_s();
        c->clock_uncertainty = std::isfinite(rtt) && rtt > 0.0 ? 0.5 * rtt : 0.0;
      }
      break;
    case v1::ControllerMessage::kState:
      OnState(*c, message.state(), now);
      break;
    default:
      break;  // a second register or an empty message: ignored
  }
}

void ExecutionEngine::OnState(Controller& c, const v1::ControllerState& s, double now) {
  const Eigen::Index n = static_cast<Eigen::Index>(c.joints.size());
  if (s.positions_size() != n) return;  // malformed state: not a heartbeat
  Eigen::VectorXd q(n);
  for (Eigen::Index j = 0; j < n; ++j) q[j] = s.positions(static_cast<int>(j));
  c.heartbeat.Beat(now);
  c.positions = q;
  c.has_state = true;
  c.next_index = static_cast<long>(s.next_index());
  c.next_index_execution = s.execution_id();
  if (c.execution_id.empty()) return;
  const auto it = executions_.find(c.execution_id);
  if (it == executions_.end()) return;
  Execution& e = *it->second;
  if (e.machine.terminal()) return;
  for (Participant& p : e.parts) {
    if (p.part.controller_id != c.id) continue;
    // The report's time on the server's clock, relative to the start.
    const double t = execution::ToServerClock(s.time_s(), p.clock_offset) - e.start;
    const execution::Deviation d =
        execution::MeasurePathDeviation(p.part.sampled.points, p.part.joints, t, p.clock_uncertainty, q,
                                        &p.hint, e.tolerance);
    e.max_deviation = std::max(e.max_deviation, d.value);
    if (const auto fault = execution::DeviationFault(d, p.part.joints, t, e.tolerance)) {
      e.fault_last_state = now;
      EndWithStop(e, now, "controller '" + c.id + "': " + *fault, false);
      Notify(e, now);
      return;
    }
    if (t >= e.duration) p.reached_end = true;
  }
}

void ExecutionEngine::AddWatcher(const std::string& execution_id, WatchStream* watcher) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = executions_.find(execution_id);
  const double now = Now();
  if (stopping_ || it == executions_.end()) {
    watcher->End(stopping_ ? grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down")
                           : grpc::Status(grpc::StatusCode::NOT_FOUND,
                                          "execution_id: no execution '" + execution_id + "'"));
    watcher->Release();
    return;
  }
  Execution& e = *it->second;
  v1::ExecutionEvent event;
  FillStatus(e, now, event.mutable_status());
  event.mutable_header()->set_request_id(watcher->call.request_id);
  if (e.settled) {
    watcher->Push(std::move(event), true);
    watcher->Release();
    return;
  }
  watcher->Push(std::move(event), false);
  e.watchers.push_back(watcher);
}

// ------------------------------------------------------------------------------ requests

std::vector<ControllerSnapshot> ExecutionEngine::Snapshot(const std::vector<std::string>& ids) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = Now();
  std::vector<ControllerSnapshot> out;
  auto copy = [&](const Controller& c) {
    ControllerSnapshot s;
    s.id = c.id;
    s.robot = c.robot;
    s.joints = c.joints;
    s.rate_hz = c.rate_hz;
    s.has_state = c.has_state;
    s.positions = c.positions;
    s.state_age_s = c.heartbeat.Age(now);
    s.execution_id = c.execution_id;
    out.push_back(std::move(s));
  };
  if (ids.empty()) {
    for (const auto& [id, c] : controllers_) copy(c);
    return out;
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const auto it = controllers_.find(ids[i]);
    if (it == controllers_.end()) {
      throw NotFound("controllers[" + std::to_string(i) + "]: no connected controller '" + ids[i] + "'");
    }
    copy(it->second);
  }
  return out;
}

v1::ExecutionStatus ExecutionEngine::Submit(PreparedExecution prepared) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) throw FailedPrecondition("the server is shutting down");
  const double now = Now();
  for (const auto& part : prepared.parts) {
    const auto it = controllers_.find(part.controller_id);
    if (it == controllers_.end()) {
      throw FailedPrecondition("controllers: controller '" + part.controller_id + "' disconnected");
    }
    const Controller& c = it->second;
    if (!c.execution_id.empty()) {
      throw FailedPrecondition("controllers: controller '" + c.id + "' is busy with execution '" +
                               c.execution_id +
                               "' (a busy controller refuses new executions; retry when it has ended)");
    }
    if (c.heartbeat.Expired(now)) {
      throw FailedPrecondition("controllers: controller '" + c.id + "' sent no state for " +
                               Fmt("%.3f", c.heartbeat.Age(now)) + " s (heartbeat timeout " +
                               Fmt("%g", timing_.heartbeat_timeout_s) + " s)");
    }
  }
  const double start = execution::ResolveStartTime(now, prepared.start_time_s, prepared.start_delay_s);
  auto e = std::make_unique<Execution>();
  e->id = "exec-" + std::to_string(next_id_++);
  e->request_id = prepared.request_id;
  e->robot = prepared.robot;
  e->start = start;
  e->duration = prepared.duration;
  e->tolerance = prepared.path_tolerance;
  e->joints = std::move(prepared.joints);
  e->state_at = std::move(prepared.state_at);
  e->dense = std::move(prepared.dense);
  e->dense_rate_hz = prepared.dense_rate_hz;
  e->full_state = std::move(prepared.full_state);
  e->scene_version = prepared.scene_version;
  e->last_event = now;
  for (auto& part : prepared.parts) {
    Controller& c = controllers_.at(part.controller_id);
    c.execution_id = e->id;
    Participant p;
    p.clock_offset = c.clock_offset;
    p.clock_uncertainty = c.clock_uncertainty;
    p.part = std::move(part);
    e->parts.push_back(std::move(p));
  }
  std::string names;
  for (const auto& p : e->parts) names += (names.empty() ? "" : ", ") + p.part.controller_id;
  log::Info("[" + e->request_id + "] " + e->id + " accepted on " + names + ": " + Fmt("%.3f", e->duration) +
            " s, starts in " + Fmt("%.3f", start - now) + " s");
  v1::ExecutionStatus status;
  FillStatus(*e, now, &status);
  Stream(*e, now);
  order_.push_back(e->id);
  executions_.emplace(e->id, std::move(e));
  Forget();
  wake_.notify_all();
  return status;
}

v1::ExecutionStatus ExecutionEngine::Get(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = executions_.find(id);
  if (it == executions_.end()) throw NotFound("execution_id: no execution '" + id + "'");
  v1::ExecutionStatus status;
  FillStatus(*it->second, Now(), &status);
  return status;
}

v1::ExecutionStatus ExecutionEngine::Stop(const std::string& id, const std::string& request_id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = executions_.find(id);
  if (it == executions_.end()) throw NotFound("execution_id: no execution '" + id + "'");
  Execution& e = *it->second;
  const double now = Now();
  if (!e.machine.terminal()) {
    EndWithStop(e, now, "stop requested (request id '" + request_id + "')", true);
    Stream(e, now);
    Notify(e, now);
  }
  v1::ExecutionStatus status;
  FillStatus(e, now, &status);
  return status;
}

void ExecutionEngine::ListControllers(v1::ListControllersResponse* out) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const double now = Now();
  out->set_server_time_s(now);
  for (const auto& [id, c] : controllers_) {
    auto* info = out->add_controllers();
    info->set_controller_id(id);
    for (const auto& j : c.joints) info->add_joint_names(j.name);
    info->set_rate_hz(c.rate_hz);
    info->set_clock_offset_s(c.clock_offset);
    info->set_last_state_age_s(c.has_state ? c.heartbeat.Age(now) : -1.0);
    info->set_execution_id(c.execution_id);
    for (Eigen::Index j = 0; j < c.positions.size(); ++j) info->add_positions(c.positions[j]);
  }
}

// ------------------------------------------------------------------------------ supervision

void ExecutionEngine::Loop() {
  std::unique_lock<std::mutex> lock(mutex_);
  auto next = std::chrono::steady_clock::now();
  const auto period = std::chrono::duration_cast<std::chrono::steady_clock::duration>(
      std::chrono::duration<double>(timing_.tick_s));
  while (!stopping_) {
    next += period;
    const auto now_tp = std::chrono::steady_clock::now();
    if (next < now_tp) next = now_tp;  // late (loaded machine): do not try to catch up
    // Idle (no controller, nothing to settle): wake every 20 ms or when a controller registers.
    bool idle = controllers_.empty();
    for (const auto& [id, e] : executions_) idle = idle && e->settled;
    if (idle) next = std::max(next, now_tp + std::chrono::milliseconds(20));
    wake_.wait_until(lock, next, [this, idle] { return stopping_ || (idle && !controllers_.empty()); });
    if (stopping_) break;
    Tick(Now());
  }
}

void ExecutionEngine::Disconnect(ControllerStream* stream, double now) {
  for (auto it = controllers_.begin(); it != controllers_.end(); ++it) {
    Controller& c = it->second;
    if (c.stream != stream) continue;
    c.stream = nullptr;
    if (!c.execution_id.empty()) {
      const auto e = executions_.find(c.execution_id);
      if (e != executions_.end() && !e->second->machine.terminal()) {
        e->second->fault_last_state = c.heartbeat.last();
        EndWithStop(*e->second, now, "controller '" + c.id + "' disconnected (its stream ended)", false);
        Notify(*e->second, now);
      }
    }
    log::Info("controller '" + c.id + "' disconnected");
    controllers_.erase(it);
    return;
  }
}

void ExecutionEngine::Tick(double now) {
  // Streams that ended: unregister their controllers (aborting their executions).
  for (auto it = streams_.begin(); it != streams_.end();) {
    ControllerStream* s = *it;
    if (s->closed()) {
      Disconnect(s, now);
      s->End(grpc::Status::OK);
      s->Release();
      it = streams_.erase(it);
    } else {
      ++it;
    }
  }
  for (auto& [id, ptr] : executions_) {
    Execution& e = *ptr;
    if (e.settled) continue;
    if (!e.machine.terminal()) {
      if (e.machine.state() == execution::ExecutionState::kQueued && now >= e.start) {
        e.machine.Start();
        Notify(e, now);
      }
      for (const Participant& p : e.parts) {
        const auto c = controllers_.find(p.part.controller_id);
        if (c == controllers_.end()) continue;  // handled by Disconnect
        if (c->second.heartbeat.Expired(now)) {
          e.fault_last_state = c->second.heartbeat.last();
          EndWithStop(e, now,
                      "controller '" + c->first + "': no state for " +
                          Fmt("%.3f", c->second.heartbeat.Age(now)) + " s (heartbeat timeout " +
                          Fmt("%g", timing_.heartbeat_timeout_s) + " s)",
                      false);
          Notify(e, now);
          break;
        }
      }
    }
    if (!e.machine.terminal() && e.machine.state() == execution::ExecutionState::kRunning &&
        now >= e.start + e.duration) {
      bool all = true;
      for (const Participant& p : e.parts) all = all && p.reached_end;
      if (all && e.machine.Succeed(now)) {
        log::Info("[" + e.request_id + "] " + e.id + " SUCCEEDED (largest deviation " +
                  Fmt("%.3g", e.max_deviation) + ")");
        Notify(e, now);
      }
    }
    if (!e.machine.terminal() && !e.recheck_running) {
      const auto robot = state_.robots.find(e.robot);
      if (robot != state_.robots.end()) {
        SceneVersionPtr current = robot->second.scenes->Current();
        if (current->version() != e.scene_version) LaunchRecheck(e, std::move(current), now);
      }
    }
    Stream(e, now);
    if (e.machine.terminal() && e.machine.Settled(now)) {
      e.settled = true;
      for (Participant& p : e.parts) {
        const auto c = controllers_.find(p.part.controller_id);
        if (c != controllers_.end() && c->second.execution_id == e.id) c->second.execution_id.clear();
      }
      Notify(e, now);
    } else if (now - e.last_event >= timing_.progress_period_s) {
      Notify(e, now);
    }
  }
  // Keepalives.
  for (auto& [id, c] : controllers_) {
    if (c.stream != nullptr && now - c.last_sent >= timing_.keepalive_period_s) {
      v1::ServerMessage m;
      m.mutable_keepalive()->set_server_time_s(now);
      Send(c, std::move(m), now);
    }
  }
}

void ExecutionEngine::LaunchRecheck(Execution& e, SceneVersionPtr scene, double now) {
  if (!e.dense || !e.full_state) return;
  e.recheck_running = true;
  const std::uint64_t version = scene->version();
  const double t = std::max(0.0, now - e.start);
  const std::size_t from = std::min(e.dense->points.empty() ? 0 : e.dense->points.size() - 1,
                                    static_cast<std::size_t>(std::floor(t * e.dense_rate_hz)));
  auto dense = e.dense;
  auto full_state = e.full_state;
  const std::string id = e.id;
  auto counter = rechecks_;
  counter->fetch_add(1);
  const bool queued =
      state_.runtime.scheduler->TrySubmit([this, id, version, from, dense, full_state, scene, counter] {
        std::optional<trajectory::Violation> hit;
        std::string error;
        try {
          trajectory::CollisionRecheck recheck;
          recheck.world = scene->World();
          recheck.full_state = *full_state;
          recheck.from_point = from;
          hit = trajectory::RecheckCollisions(*dense, recheck);
        } catch (const std::exception& ex) {
          error = ex.what();
        }
        {
          std::lock_guard<std::mutex> lock(mutex_);
          const auto it = executions_.find(id);
          if (it != executions_.end()) {
            Execution& e = *it->second;
            e.recheck_running = false;
            e.scene_version = version;
            const double now = Now();
            if (!e.machine.terminal() && (hit.has_value() || !error.empty())) {
              EndWithStop(e, now,
                          "scene version " + std::to_string(version) + ": " +
                              (hit ? "the remaining path collides: " + hit->message
                                   : "the remaining path could not be re-checked: " + error),
                          false);
              Stream(e, now);
              Notify(e, now);
            }
          }
        }
        counter->fetch_sub(1);
      });
  if (!queued) {
    // Queue full: try again on a later tick.
    e.recheck_running = false;
    counter->fetch_sub(1);
  }
}

void ExecutionEngine::EndWithStop(Execution& e, double now, const std::string& reason, bool stop_request) {
  if (e.machine.terminal()) return;
  const double ts = now + timing_.stop_lead_s;
  double settle = now;
  const double t_rel = ts - e.start;
  if (t_rel <= 0.0) {
    // Not started: drop whatever was sent.
    for (Participant& p : e.parts) {
      p.stop_points.clear();
      p.stop_pending = p.next_send > 0;
    }
  } else if (t_rel < e.duration) {
    // The commanded state at ts of every joint, then one synchronised stop.
    const Eigen::Index n = static_cast<Eigen::Index>(e.joints.size());
    Eigen::VectorXd q(n), v(n), qp, qv, qa;
    if (e.state_at) {
      e.state_at(t_rel, q, v);
    } else {
      for (Participant& p : e.parts) {
        std::size_t hint = 0;
        execution::InterpolatePoints(p.part.sampled.points, t_rel, qp, qv, qa, &hint);
        for (std::size_t i = 0; i < p.part.columns.size(); ++i) {
          q[p.part.columns[i]] = qp[static_cast<Eigen::Index>(i)];
          v[p.part.columns[i]] = qv[static_cast<Eigen::Index>(i)];
        }
      }
    }
    const execution::StopProfile stop = execution::MakeStopProfile(ts, q, v, e.joints);
    for (Participant& p : e.parts) {
      p.stop_points = execution::SampleStop(stop, e.start, p.part.sampled.points.empty() ? 500.0 : [&] {
        const auto c = controllers_.find(p.part.controller_id);
        return c != controllers_.end() ? c->second.rate_hz : 500.0;
      }(), p.part.columns);
      p.stop_pending = true;
    }
    e.stop_start = ts;
    e.stop_end = stop.end_time();
    e.stop_elapsed = t_rel;
    settle = stop.end_time();
  } else {
    // The trajectory ends before a stop could begin: its last points are the stop.
    settle = e.start + e.duration;
  }
  if (stop_request) {
    e.machine.Stop(now, reason, settle);
  } else {
    e.machine.Abort(now, reason, settle);
  }
  log::Info("[" + e.request_id + "] " + e.id + " " + execution::StateName(e.machine.state()) + ": " + reason);
}

void ExecutionEngine::Stream(Execution& e, double now) {
  for (Participant& p : e.parts) {
    const auto it = controllers_.find(p.part.controller_id);
    if (it == controllers_.end() || it->second.stream == nullptr) continue;
    Controller& c = it->second;
    if (p.stop_pending) {
      p.stop_pending = false;
      v1::ServerMessage m;
      auto* b = m.mutable_setpoints();
      b->set_execution_id(e.id);
      b->set_kind(v1::SetpointBatch::STOP);
      b->set_first_index(0);
      b->set_final(true);
      for (const auto& point : p.stop_points) {
        ToSetpoint(point, execution::ToControllerClock(point.time, p.clock_offset), b->add_points());
      }
      Send(c, std::move(m), now);
      p.final_sent = true;
      continue;
    }
    if (e.machine.terminal() || p.final_sent) continue;
    const auto& points = p.part.sampled.points;
    // Flow control: within the look-ahead window and the controller's buffer.
    const long acked = c.next_index_execution == e.id ? c.next_index : 0;
    v1::ServerMessage m;
    auto* b = m.mutable_setpoints();
    b->set_execution_id(e.id);
    b->set_kind(v1::SetpointBatch::TRAJECTORY);
    b->set_first_index(static_cast<long>(p.next_send));
    while (p.next_send < points.size() && b->points_size() < static_cast<int>(kMaxBatchPoints) &&
           e.start + points[p.next_send].time <= now + timing_.lookahead_s &&
           static_cast<long>(p.next_send) - acked < c.buffer_capacity) {
      ToSetpoint(points[p.next_send],
                 execution::ToControllerClock(e.start + points[p.next_send].time, p.clock_offset),
                 b->add_points());
      ++p.next_send;
    }
    if (b->points_size() == 0) continue;
    if (p.next_send == points.size()) {
      b->set_final(true);
      p.final_sent = true;
    }
    Send(c, std::move(m), now);
  }
}

void ExecutionEngine::Send(Controller& c, v1::ServerMessage message, double now) {
  if (c.stream == nullptr) return;
  c.stream->Send(std::move(message));
  c.last_sent = now;
}

void ExecutionEngine::FillStatus(const Execution& e, double now, v1::ExecutionStatus* out) const {
  out->set_execution_id(e.id);
  out->set_state(ToProto(e.machine.state()));
  out->set_reason(e.machine.reason());
  for (const Participant& p : e.parts) out->add_controllers(p.part.controller_id);
  out->set_start_time_s(e.start);
  out->set_duration_s(e.duration);
  out->set_server_time_s(now);
  double elapsed = std::clamp(now - e.start, 0.0, e.duration);
  if (e.machine.terminal()) {
    elapsed =
        e.stop_start > 0.0 ? e.stop_elapsed : std::clamp(e.machine.end_time() - e.start, 0.0, e.duration);
  }
  out->set_elapsed_s(elapsed);
  out->set_end_time_s(e.machine.end_time());
  out->set_stop_start_time_s(e.stop_start);
  out->set_stop_end_time_s(e.stop_end);
  out->set_settled(e.settled);
  out->set_last_state_time_s(e.fault_last_state);
  out->set_max_deviation(e.max_deviation);
  out->set_scene_version(e.scene_version);
}

void ExecutionEngine::Notify(Execution& e, double now) {
  e.last_event = now;
  if (e.watchers.empty()) return;
  v1::ExecutionEvent event;
  FillStatus(e, now, event.mutable_status());
  event.mutable_header()->set_server_version(SYNERGOS_VERSION);
  for (auto it = e.watchers.begin(); it != e.watchers.end();) {
    WatchStream* w = *it;
    if (w->cancelled()) {
      w->End(grpc::Status(grpc::StatusCode::CANCELLED, "the watch was cancelled"));
      w->Release();
      it = e.watchers.erase(it);
      continue;
    }
    v1::ExecutionEvent copy = event;
    copy.mutable_header()->set_request_id(w->call.request_id);
    w->Push(std::move(copy), e.settled);
    if (e.settled) {
      w->Release();
      it = e.watchers.erase(it);
    } else {
      ++it;
    }
  }
}

void ExecutionEngine::Forget() {
  while (order_.size() > kHistory) {
    const auto it = executions_.find(order_.front());
    if (it != executions_.end() && !it->second->settled) break;
    if (it != executions_.end()) executions_.erase(it);
    order_.pop_front();
  }
}

}  // namespace synergos::server
