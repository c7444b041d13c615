#pragma once
// The server side of the Execution service (docs/execution.md): the connected controllers, the
// executions, and one supervision thread that every millisecond starts executions at their start
// time, streams setpoints within each controller's look-ahead window and buffer, checks heartbeats,
// the end of executions and scene updates, commands stops and sends keepalives. The gRPC reactors
// (execution_streams.h) only hand messages in and take messages out; the logic that is not transport
// lives in core/execution.
//
// Locking: one engine mutex guards controllers and executions. Streams have their own mutex for
// their write queue and are never called back into the engine while it is held by them.

#include <Eigen/Core>
#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "core/execution/execution_state.h"
#include "core/execution/stop_profile.h"
#include "core/execution/supervision.h"
#include "core/trajectory/sampling.h"
#include "core/trajectory/trajectory.h"
#include "server/scene_registry.h"
#include "synergos/v1/execution.grpc.pb.h"

namespace synergos::server {

struct ServerState;
class ControllerStream;
class WatchStream;

/// Fixed figures of the protocol (docs/execution.md).
struct ExecutionTiming {
  double heartbeat_timeout_s = execution::kHeartbeatTimeout;  ///< 0.2 s
  double lookahead_s = 0.1;          ///< setpoints are sent this far ahead of their time
  double keepalive_period_s = 0.05;  ///< something is sent to every controller at least this often
  double stop_lead_s = 0.004;        ///< a stop begins this long after the fault is decided
  double tick_s = 0.001;             ///< supervision period
  double progress_period_s = 0.1;    ///< status events of a running execution
};

/// What a controller looks like to Execute (a copy taken under the engine lock).
struct ControllerSnapshot {
  std::string id;
  std::string robot;
  std::vector<trajectory::TrajectoryJoint> joints;  ///< its joints, in its order, with their limits
  double rate_hz = 0.0;
  bool has_state = false;
  Eigen::VectorXd positions;
  double state_age_s = 0.0;
  std::string execution_id;  ///< empty when free
};

/// An execution ready to be accepted: validated for every controller.
struct PreparedExecution {
  std::string request_id;
  std::string robot;
  double start_time_s = 0.0;  ///< as requested (0: use the delay)
  double start_delay_s = 0.0;
  double duration = 0.0;
  double path_tolerance = 1e-3;
  struct Part {
    std::string controller_id;
    std::vector<trajectory::TrajectoryJoint> joints;
    trajectory::SampledTrajectory sampled;  ///< times from the start
    std::vector<Eigen::Index> columns;      ///< each joint's index in `joints` of the execution
  };
  std::vector<Part> parts;
  std::vector<trajectory::TrajectoryJoint> joints;  ///< every joint of every part, part by part
  /// The commanded state of `joints` at `t` seconds from the start, evaluated on the time law itself
  /// (not on the samples), where a stop begins.
  std::function<void(double t, Eigen::VectorXd& position, Eigen::VectorXd& velocity)> state_at;
  /// Every joint at the highest controller rate, for the dense collision re-check on scene updates
  /// (names: robot variables).
  std::shared_ptr<const trajectory::SampledTrajectory> dense;
  double dense_rate_hz = 0.0;
  std::shared_ptr<const Eigen::VectorXd> full_state;  ///< the robot's state around the moving joints
  std::uint64_t scene_version = 0;
};

class ExecutionEngine {
 public:
  ExecutionEngine(ServerState& state, ExecutionTiming timing = {});
  ~ExecutionEngine();
  ExecutionEngine(const ExecutionEngine&) = delete;
  ExecutionEngine& operator=(const ExecutionEngine&) = delete;

  /// Aborts every execution (with a stop), ends every stream, stops the thread. Idempotent.
  void Shutdown();

  /// The server's clock, s (CLOCK_MONOTONIC).
  static double Now();
  const ExecutionTiming& timing() const { return timing_; }
  ServerState& state() { return state_; }

  // ---- streams (called by the reactors)
  /// A new controller stream; the engine holds a reference until it removes the stream.
  void AddStream(ControllerStream* stream);
  /// The first message of a stream. Returns OK or the status to end the stream with.
  grpc::Status Register(ControllerStream* stream, const v1::Register& reg, const std::string& request_id);
  void OnMessage(ControllerStream* stream, const v1::ControllerMessage& message);
  void AddWatcher(const std::string& execution_id, WatchStream* watcher);

  // ---- requests
  /// Copies of the named controllers (all connected ones when `ids` is empty).
  /// @throws NotFound naming "controllers[i]".
  std::vector<ControllerSnapshot> Snapshot(const std::vector<std::string>& ids) const;
  /// Accepts an execution: every controller still connected, free, with a fresh state.
  /// @throws FailedPrecondition (busy, stale, gone), InvalidArgument (start time).
  v1::ExecutionStatus Submit(PreparedExecution prepared);
  /// @throws NotFound naming "execution_id".
  v1::ExecutionStatus Get(const std::string& id) const;
  v1::ExecutionStatus Stop(const std::string& id, const std::string& request_id);
  void ListControllers(v1::ListControllersResponse* out) const;

 private:
  struct Participant {
    PreparedExecution::Part part;
    /// The controller's clock offset when the execution was accepted: every setpoint and state of
    /// this execution is converted with it, so that a new estimate cannot shift its time grid.
    double clock_offset = 0.0;
    /// Half the round trip of the probe behind that offset: the uncertainty of a report's time,
    /// used as the deviation check's time window (MeasurePathDeviation).
    double clock_uncertainty = 0.0;
    std::size_t next_send = 0;  // next trajectory point to send
    bool final_sent = false;
    std::size_t hint = 0;                                  // interpolation hint of the deviation check
    bool reached_end = false;                              // a state after the end, within tolerance
    std::vector<trajectory::TrajectoryPoint> stop_points;  // server clock times
    bool stop_pending = false;                             // stop_points (or an empty STOP) still to send
  };
  struct Execution {
    std::string id;
    std::string request_id;
    std::string robot;
    execution::ExecutionStateMachine machine;
    double start = 0.0, duration = 0.0, tolerance = 1e-3;
    std::vector<Participant> parts;
    std::vector<trajectory::TrajectoryJoint> joints;
    std::function<void(double, Eigen::VectorXd&, Eigen::VectorXd&)> state_at;
    std::shared_ptr<const trajectory::SampledTrajectory> dense;
    double dense_rate_hz = 0.0;
    std::shared_ptr<const Eigen::VectorXd> full_state;
    std::uint64_t scene_version = 0;
    bool recheck_running = false;
    double max_deviation = 0.0;
    double fault_last_state = 0.0;
    double stop_start = 0.0, stop_end = 0.0, stop_elapsed = 0.0;
    bool settled = false;
    double last_event = 0.0;
    std::vector<WatchStream*> watchers;
  };
  struct Controller {
    std::string id;
    std::string robot;
    std::vector<trajectory::TrajectoryJoint> joints;
    double rate_hz = 0.0;
    int buffer_capacity = 1000;
    double clock_offset = 0.0;
    double clock_uncertainty = 0.0;  // half the reported round trip, s
    execution::HeartbeatMonitor heartbeat;
    bool has_state = false;
    Eigen::VectorXd positions;
    long next_index = 0;
    std::string next_index_execution;
    std::string execution_id;
    ControllerStream* stream = nullptr;
    double last_sent = 0.0;
  };

  void Loop();
  void Tick(double now);
  /// Ends `e` as ABORTED (`stop` false) or STOPPED with a stop from the commanded state.
  void EndWithStop(Execution& e, double now, const std::string& reason, bool stop_request);
  void Stream(Execution& e, double now);
  void Send(Controller& c, v1::ServerMessage message, double now);
  void Notify(Execution& e, double now);
  void FillStatus(const Execution& e, double now, v1::ExecutionStatus* out) const;
  void LaunchRecheck(Execution& e, SceneVersionPtr scene, double now);
  void OnState(Controller& c, const v1::ControllerState& s, double now);
  void Disconnect(ControllerStream* stream, double now);
  Controller* FindByStream(ControllerStream* stream);
  void Forget();  // drops the oldest settled executions beyond the history

  ServerState& state_;
  ExecutionTiming timing_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::vector<ControllerStream*> streams_;         // every stream the engine holds
  std::map<std::string, Controller> controllers_;  // registered, by id
  std::map<std::string, std::unique_ptr<Execution>> executions_;
  std::deque<std::string> order_;  // execution ids, oldest first
  std::uint64_t next_id_ = 1;
  std::shared_ptr<std::atomic<int>> rechecks_ = std::make_shared<std::atomic<int>>(0);
  std::thread thread_;
};

}  // namespace synergos::server
