// Execution: Execute prepares an execution (timing, sampling per controller, the validation gate,
// the dense collision check) on a scheduler worker and hands it to the engine; the other RPCs read
// or change the engine's state (docs/execution.md).
#include <algorithm>
#include <cmath>
#include <set>

#include "core/common/error.h"
#include "core/execution/timed_trajectory.h"
#include "core/trajectory/validate.h"
#include "server/execution_engine.h"
#include "server/execution_streams.h"
#include "server/services.h"

namespace synergos::server {
namespace {

double Scaling(double value, const std::string& field) {
  if (value == 0.0) return 1.0;
  if (!(value > 0.0 && value <= 1.0)) {
    throw InvalidArgument(field, "expected a factor in (0, 1] (0 for 1), got " + std::to_string(value));
  }
  return value;
}

/// Runs the gate for one controller and throws its refusal prefixed with the controller.
void Gate(const trajectory::SampledTrajectory& sampled, const ControllerSnapshot& c,
          const trajectory::ValidationParams& params) {
  const trajectory::ValidationReport report =
      trajectory::ValidateTrajectory(sampled, c.joints, c.positions, params);
  if (report.ok()) return;
  try {
    trajectory::ThrowIfRefused(report);
  } catch (const InvalidArgument&) {
    throw InvalidArgument(
        "trajectory", "refused by the validation gate for controller '" + c.id + "': " + report.Summary());
  } catch (const FailedPrecondition&) {
    throw FailedPrecondition("trajectory: refused by the validation gate for controller '" + c.id +
                             "': " + report.Summary());
  }
}

void RunExecute(ServerState& state, ExecutionEngine& engine, Call& call, const v1::ExecuteRequest& r,
                v1::ExecuteResponse& out) {
  const RobotEntry& robot = state.Robot(r.robot());
  const robot::RobotModel& model = *robot.model;
  const v1::JointTrajectory& t = r.trajectory();
  if (t.joint_names_size() == 0)
    throw InvalidArgument("trajectory.joint_names", "expected at least one joint");
  std::vector<std::string> names(t.joint_names().begin(), t.joint_names().end());
  std::set<std::string> seen;
  for (std::size_t i = 0; i < names.size(); ++i) {
    const std::string field = "trajectory.joint_names[" + std::to_string(i) + "]";
    try {
      model.FindVariable(names[i]);
    } catch (const NotFound& e) {
      throw NotFound(field + ": " + e.what());
    }
    if (!seen.insert(names[i]).second)
      throw InvalidArgument(field, "joint '" + names[i] + "' is given twice");
  }
  const int n = static_cast<int>(names.size());
  if (t.points_size() == 0) throw InvalidArgument("trajectory.points", "expected at least one point");
  bool timed = false;
  for (int i = 0; i < t.points_size(); ++i) {
    const v1::TrajectoryPoint& p = t.points(i);
    const std::string field = "trajectory.points[" + std::to_string(i) + "]";
    if (p.positions_size() != n) {
      throw InvalidArgument(field + ".positions", "expected " + std::to_string(n) +
                                                      " values (one per joint name), got " +
                                                      std::to_string(p.positions_size()));
    }
    for (int j = 0; j < n; ++j) {
      if (!std::isfinite(p.positions(j))) {
        throw InvalidArgument(field + ".positions[" + std::to_string(j) + "]",
                              "expected a finite value for joint '" + names[static_cast<std::size_t>(j)] +
                                  "', got " + std::to_string(p.positions(j)));
      }
    }
    timed = timed || p.time_from_start_s() != 0.0 || p.velocities_size() != 0;
  }
  const double tolerance = r.path_tolerance() == 0.0 ? 1e-3 : r.path_tolerance();
  if (!(tolerance > 0.0 && tolerance <= 1.0)) {
    throw InvalidArgument("path_tolerance", "expected a tolerance in (0, 1] rad or m (0 for 0.001), got " +
                                                std::to_string(r.path_tolerance()));
  }
  if (!std::isfinite(r.start_time_s()) || r.start_time_s() < 0.0) {
    throw InvalidArgument("start_time_s",
                          "expected a finite time >= 0, got " + std::to_string(r.start_time_s()));
  }
  if (!std::isfinite(r.start_delay_s()) || r.start_delay_s() < 0.0) {
    throw InvalidArgument("start_delay_s",
                          "expected a finite delay >= 0, got " + std::to_string(r.start_delay_s()));
  }

  // The controllers: named, or every connected one driving a joint of the trajectory.
  std::vector<std::string> ids(r.controllers().begin(), r.controllers().end());
  std::vector<ControllerSnapshot> controllers;
  if (ids.empty()) {
    for (ControllerSnapshot& c : engine.Snapshot({})) {
      if (c.robot != model.name()) continue;
      const bool drives =
          std::any_of(c.joints.begin(), c.joints.end(),
                      [&](const trajectory::TrajectoryJoint& j) { return seen.count(j.name) != 0; });
      if (drives) controllers.push_back(std::move(c));
    }
  } else {
    std::set<std::string> unique;
    for (std::size_t i = 0; i < ids.size(); ++i) {
      if (!unique.insert(ids[i]).second) {
        throw InvalidArgument("controllers[" + std::to_string(i) + "]",
                              "controller '" + ids[i] + "' is given twice");
      }
    }
    controllers = engine.Snapshot(ids);
  }
  std::set<std::string> driven;
  for (std::size_t i = 0; i < controllers.size(); ++i) {
    const ControllerSnapshot& c = controllers[i];
    const std::string field = ids.empty() ? "controllers" : "controllers[" + std::to_string(i) + "]";
    if (c.robot != model.name()) {
      throw InvalidArgument(
          field, "controller '" + c.id + "' drives robot '" + c.robot + "', not '" + model.name() + "'");
    }
    for (const auto& j : c.joints) {
      if (seen.count(j.name) == 0) {
        throw InvalidArgument("trajectory.joint_names", "controller '" + c.id + "' drives joint '" + j.name +
                                                            "', which the trajectory does not give");
      }
      driven.insert(j.name);
    }
    if (!c.execution_id.empty()) {
      throw FailedPrecondition(field + ": controller '" + c.id + "' is busy with execution '" +
                               c.execution_id +
                               "' (a busy controller refuses new executions; retry when it has ended)");
    }
    if (!c.has_state)
      throw FailedPrecondition(field + ": controller '" + c.id + "' has reported no state yet");
  }
  for (const std::string& name : names) {
    if (driven.count(name) == 0) {
      throw InvalidArgument(ids.empty() ? "trajectory.joint_names" : "controllers",
                            "joint '" + name + "' of the trajectory is driven by no " +
                                (ids.empty() ? "connected" : "given") + " controller");
    }
  }

  // Timing: the server parameterises a path; a timed trajectory is interpolated.
  const auto joints = trajectory::JointsFromModel(model, names);
  const bool jerk = r.timing().profile() == v1::Timing::JERK_LIMITED;
  std::optional<trajectory::Trajectory> timed_law;
  std::optional<execution::TimedTrajectory> given;
  if (timed) {
    std::vector<trajectory::TrajectoryPoint> points;
    for (int i = 0; i < t.points_size(); ++i) {
      const v1::TrajectoryPoint& p = t.points(i);
      trajectory::TrajectoryPoint q;
      q.time = p.time_from_start_s();
      q.position = Eigen::Map<const Eigen::VectorXd>(p.positions().data(), n);
      if (p.velocities_size() == n) {
        q.velocity = Eigen::Map<const Eigen::VectorXd>(p.velocities().data(), n);
      } else {
        q.velocity.resize(p.velocities_size());
      }
      points.push_back(std::move(q));
    }
    given.emplace(names, std::move(points));
  } else {
    std::vector<Eigen::VectorXd> waypoints;
    for (int i = 0; i < t.points_size(); ++i) {
      waypoints.push_back(Eigen::Map<const Eigen::VectorXd>(t.points(i).positions().data(), n));
    }
    trajectory::TimeParameterizationParams params;
    params.profile = jerk ? trajectory::Profile::kJerkLimited : trajectory::Profile::kTimeOptimal;
    params.max_deviation = std::min(tolerance, 0.1);
    params.velocity_scaling = Scaling(r.timing().velocity_scaling(), "timing.velocity_scaling");
    params.acceleration_scaling = Scaling(r.timing().acceleration_scaling(), "timing.acceleration_scaling");
    params.jerk_scaling = params.acceleration_scaling;
    timed_law = trajectory::Parameterize(waypoints, joints, params);
  }
  call.CheckStop();
  auto sample = [&](double rate, const std::vector<std::string>& subset) {
    return timed_law ? trajectory::Sample(*timed_law, rate, subset) : given->Sample(rate, subset);
  };

  PreparedExecution prepared;
  prepared.request_id = call.request_id;
  prepared.robot = model.name();
  prepared.start_time_s = r.start_time_s();
  prepared.start_delay_s = r.start_delay_s();
  prepared.duration = timed_law ? timed_law->duration() : given->duration();
  prepared.path_tolerance = tolerance;
  trajectory::ValidationParams gate;
  gate.start_tolerance = tolerance;
  gate.check_jerk = jerk && !timed;
  double max_rate = 0.0;
  for (const ControllerSnapshot& c : controllers) {
    PreparedExecution::Part part;
    part.controller_id = c.id;
    part.joints = c.joints;
    std::vector<std::string> subset;
    for (const auto& j : c.joints) {
      subset.push_back(j.name);
      part.columns.push_back(static_cast<Eigen::Index>(prepared.joints.size()));
      prepared.joints.push_back(j);
    }
    part.sampled = sample(c.rate_hz, subset);
    Gate(part.sampled, c, gate);
    max_rate = std::max(max_rate, c.rate_hz);
    prepared.parts.push_back(std::move(part));
  }
  // The commanded state where a stop begins, on the time law itself, in prepared.joints order.
  {
    std::vector<Eigen::Index> from;  // column of the trajectory for each prepared joint
    for (const auto& j : prepared.joints) {
      from.push_back(
          static_cast<Eigen::Index>(std::find(names.begin(), names.end(), j.name) - names.begin()));
    }
    if (timed_law) {
      auto law = std::make_shared<const trajectory::Trajectory>(*timed_law);
      prepared.state_at = [law, from](double t, Eigen::VectorXd& q, Eigen::VectorXd& v) {
        Eigen::VectorXd p, pv, pa;
        law->Evaluate(t, p, pv, pa);
        q.resize(static_cast<Eigen::Index>(from.size()));
        v.resize(q.size());
        for (std::size_t i = 0; i < from.size(); ++i) {
          q[static_cast<Eigen::Index>(i)] = p[from[i]];
          v[static_cast<Eigen::Index>(i)] = pv[from[i]];
        }
      };
    } else {
      auto law = std::make_shared<const execution::TimedTrajectory>(*given);
      prepared.state_at = [law, from](double t, Eigen::VectorXd& q, Eigen::VectorXd& v) {
        Eigen::VectorXd p, pv, pa;
        execution::InterpolatePoints(law->points(), t, p, pv, pa);
        q.resize(static_cast<Eigen::Index>(from.size()));
        v.resize(q.size());
        for (std::size_t i = 0; i < from.size(); ++i) {
          q[static_cast<Eigen::Index>(i)] = p[from[i]];
          v[static_cast<Eigen::Index>(i)] = pv[from[i]];
        }
      };
    }
  }
  call.CheckStop();

  // The dense collision check against the current scene, around the robot's reported state.
  auto dense = std::make_shared<trajectory::SampledTrajectory>(sample(max_rate, names));
  Eigen::VectorXd full = model.HomeState();
  for (const ControllerSnapshot& c : engine.Snapshot({})) {
    if (c.robot != model.name() || !c.has_state) continue;
    for (std::size_t j = 0; j < c.joints.size(); ++j) {
      full[model.FindVariable(c.joints[j].name)] = c.positions[static_cast<Eigen::Index>(j)];
    }
  }
  const SceneVersionPtr scene = robot.scenes->Current();
  trajectory::CollisionRecheck recheck;
  recheck.world = scene->World();
  recheck.full_state = full;
  if (const auto hit = trajectory::RecheckCollisions(*dense, recheck)) {
    throw FailedPrecondition("trajectory: the path collides in scene version " +
                             std::to_string(scene->version()) + ": " + hit->message);
  }
  prepared.dense = std::move(dense);
  prepared.dense_rate_hz = max_rate;
  prepared.full_state = std::make_shared<const Eigen::VectorXd>(std::move(full));
  prepared.scene_version = scene->version();
  call.CheckStop();
  *out.mutable_status() = engine.Submit(std::move(prepared));
  out.set_execution_id(out.status().execution_id());
}

void RequireId(const std::string& id) {
  if (id.empty()) throw InvalidArgument("execution_id", "expected an execution id (\"exec-<n>\")");
}

}  // namespace

ExecutionService::ExecutionService(ServerState& state)
    : state_(state), engine_(std::make_unique<ExecutionEngine>(state)) {}

ExecutionService::~ExecutionService() = default;

void ExecutionService::Shutdown() {
  engine_->Shutdown();
}

grpc::ServerBidiReactor<v1::ControllerMessage, v1::ServerMessage>* ExecutionService::Connect(
    grpc::CallbackServerContext* ctx) {
  auto* stream = new ControllerStream(engine_.get(), &state_.runtime, ctx);
  engine_->AddStream(stream);
  return stream;
}

grpc::ServerUnaryReactor* ExecutionService::Execute(grpc::CallbackServerContext* ctx,
                                                    const v1::ExecuteRequest* req,
                                                    v1::ExecuteResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Execution.Execute", req, resp,
                    [this](Call& call, const v1::ExecuteRequest& r, v1::ExecuteResponse& out) {
                      RunExecute(state_, *engine_, call, r, out);
                    });
}

grpc::ServerUnaryReactor* ExecutionService::GetExecution(grpc::CallbackServerContext* ctx,
                                                         const v1::GetExecutionRequest* req,
                                                         v1::GetExecutionResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Execution.GetExecution", req, resp,
                    [this](Call&, const v1::GetExecutionRequest& r, v1::GetExecutionResponse& out) {
                      RequireId(r.execution_id());
                      *out.mutable_status() = engine_->Get(r.execution_id());
                    });
}

grpc::ServerUnaryReactor* ExecutionService::Stop(grpc::CallbackServerContext* ctx, const v1::StopRequest* req,
                                                 v1::StopResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Execution.Stop", req, resp,
                    [this](Call& call, const v1::StopRequest& r, v1::StopResponse& out) {
                      RequireId(r.execution_id());
                      *out.mutable_status() = engine_->Stop(r.execution_id(), call.request_id);
                    });
}

grpc::ServerUnaryReactor* ExecutionService::ListControllers(grpc::CallbackServerContext* ctx,
                                                            const v1::ListControllersRequest* req,
                                                            v1::ListControllersResponse* resp) {
  return ServeUnary(state_.runtime, ctx, "Execution.ListControllers", req, resp,
                    [this](Call&, const v1::ListControllersRequest&, v1::ListControllersResponse& out) {
                      engine_->ListControllers(&out);
                    });
}

grpc::ServerWriteReactor<v1::ExecutionEvent>* ExecutionService::WatchExecution(
    grpc::CallbackServerContext* ctx, const v1::WatchExecutionRequest* req) {
  auto* stream = new WatchStream();
  stream->call.method = "Execution.WatchExecution";
  const grpc::Status admitted = AdmitCall(state_.runtime, ctx, req->header(), stream->call);
  if (!admitted.ok()) {
    stream->End(admitted);
    stream->Release();
    return stream;
  }
  if (req->execution_id().empty()) {
    stream->End(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT, "execution_id: expected an execution id"));
    stream->Release();
    return stream;
  }
  // The engine takes the handler's reference.
  engine_->AddWatcher(req->execution_id(), stream);
  return stream;
}

}  // namespace synergos::server
