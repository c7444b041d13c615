#pragma once
// The gRPC services: thin adapters that turn a request into core calls and the results into a
// response (docs/server.md). Each RPC body runs on the scheduler through ServeUnary (call.h).
// Every RPC of the API is served: Robot, Scene, Planning, Mapping, Synergies, Evaluation and Execution.

#include <map>
#include <memory>
#include <string>

#include "core/planning/thread_pool.h"
#include "core/robot/robot_model.h"
#include "server/call.h"
#include "server/model_registry.h"
#include "server/scene_registry.h"
#include "synergos/v1/evaluation.grpc.pb.h"
#include "synergos/v1/execution.grpc.pb.h"
#include "synergos/v1/mapping.grpc.pb.h"
#include "synergos/v1/planning.grpc.pb.h"
#include "synergos/v1/robot.grpc.pb.h"
#include "synergos/v1/scene.grpc.pb.h"
#include "synergos/v1/synergies.grpc.pb.h"

namespace synergos::server {

/// One loaded robot and its scenes.
struct RobotEntry {
  robot::RobotModelPtr model;
  std::unique_ptr<SceneRegistry> scenes;
};

/// Everything the services share. Built before the server starts; immutable afterwards except
/// through the registries' own locks.
struct ServerState {
  Runtime runtime;
  std::map<std::string, RobotEntry> robots;
  std::string default_robot;
  std::unique_ptr<ModelRegistry> models;  ///< models of the default robot
  /// The one pool every Plan call races its instances on, sized to the cores (worker_threads):
  /// however many Plan calls run, at most this many planner instances run at once.
  std::unique_ptr<planning::ThreadPool> planning_pool;
  std::string robots_dir;  ///< robot descriptions (tasks: <robots_dir>/<robot>/tasks)
  std::string data_dir;    ///< recordings of Mapping.MapFile and Synergies.Learn; empty: none

  /// `name` empty: the default robot. @throws NotFound naming "robot".
  const RobotEntry& Robot(const std::string& name) const;
};

class RobotService final : public v1::Robot::CallbackService {
 public:
  explicit RobotService(ServerState& state) : state_(state) {}
  grpc::ServerUnaryReactor* GetRobot(grpc::CallbackServerContext*, const v1::GetRobotRequest*,
                                     v1::GetRobotResponse*) override;
  grpc::ServerUnaryReactor* GetGroup(grpc::CallbackServerContext*, const v1::GetGroupRequest*,
                                     v1::GetGroupResponse*) override;
  grpc::ServerUnaryReactor* GetNamedState(grpc::CallbackServerContext*, const v1::GetNamedStateRequest*,
                                          v1::GetNamedStateResponse*) override;
  grpc::ServerUnaryReactor* ComputeFk(grpc::CallbackServerContext*, const v1::ComputeFkRequest*,
                                      v1::ComputeFkResponse*) override;
  grpc::ServerUnaryReactor* ComputeIk(grpc::CallbackServerContext*, const v1::ComputeIkRequest*,
                                      v1::ComputeIkResponse*) override;

 private:
  ServerState& state_;
};

class SceneService final : public v1::Scene::CallbackService {
 public:
  explicit SceneService(ServerState& state) : state_(state) {}
  grpc::ServerUnaryReactor* ApplySceneDiff(grpc::CallbackServerContext*, const v1::ApplySceneDiffRequest*,
                                           v1::ApplySceneDiffResponse*) override;
  grpc::ServerUnaryReactor* InsertPointCloud(grpc::CallbackServerContext*, const v1::InsertPointCloudRequest*,
                                             v1::InsertPointCloudResponse*) override;
  grpc::ServerUnaryReactor* ClearRegion(grpc::CallbackServerContext*, const v1::ClearRegionRequest*,
                                        v1::ClearRegionResponse*) override;
  grpc::ServerUnaryReactor* SetPadding(grpc::CallbackServerContext*, const v1::SetPaddingRequest*,
                                       v1::SetPaddingResponse*) override;
  grpc::ServerUnaryReactor* GetScene(grpc::CallbackServerContext*, const v1::GetSceneRequest*,
                                     v1::GetSceneResponse*) override;
  grpc::ServerUnaryReactor* GetSceneVersion(grpc::CallbackServerContext*, const v1::GetSceneVersionRequest*,
                                            v1::GetSceneVersionResponse*) override;

 private:
  ServerState& state_;
};

class SynergiesService final : public v1::Synergies::CallbackService {
 public:
  explicit SynergiesService(ServerState& state) : state_(state) {}
  grpc::ServerUnaryReactor* ListModels(grpc::CallbackServerContext*, const v1::ListModelsRequest*,
                                       v1::ListModelsResponse*) override;
  grpc::ServerUnaryReactor* GetModel(grpc::CallbackServerContext*, const v1::GetModelRequest*,
                                     v1::GetModelResponse*) override;
  grpc::ServerUnaryReactor* PutModel(grpc::CallbackServerContext*, const v1::PutModelRequest*,
                                     v1::PutModelResponse*) override;
  grpc::ServerUnaryReactor* DeleteModel(grpc::CallbackServerContext*, const v1::DeleteModelRequest*,
                                        v1::DeleteModelResponse*) override;
  grpc::ServerUnaryReactor* ReloadModels(grpc::CallbackServerContext*, const v1::ReloadModelsRequest*,
                                         v1::ReloadModelsResponse*) override;
  grpc::ServerUnaryReactor* TaskLikeness(grpc::CallbackServerContext*, const v1::TaskLikenessRequest*,
                                         v1::TaskLikenessResponse*) override;
  grpc::ServerUnaryReactor* Learn(grpc::CallbackServerContext*, const v1::LearnRequest*,
                                  v1::LearnResponse*) override;
  grpc::ServerUnaryReactor* SelectForTask(grpc::CallbackServerContext*, const v1::SelectForTaskRequest*,
                                          v1::SelectForTaskResponse*) override;

 private:
  ServerState& state_;
};

class EvaluationService final : public v1::Evaluation::CallbackService {
 public:
  explicit EvaluationService(ServerState& state) : state_(state) {}
  grpc::ServerUnaryReactor* EvaluatePath(grpc::CallbackServerContext*, const v1::EvaluatePathRequest*,
                                         v1::EvaluatePathResponse*) override;

 private:
  ServerState& state_;
};

class PlanningService final : public v1::Planning::CallbackService {
 public:
  explicit PlanningService(ServerState& state) : state_(state) {}
  grpc::ServerUnaryReactor* Plan(grpc::CallbackServerContext*, const v1::PlanRequest*, v1::PlanResponse*) override;
  grpc::ServerWriteReactor<v1::PlanEvent>* PlanWithProgress(grpc::CallbackServerContext*,
                                                             const v1::PlanRequest*) override;

 private:
  ServerState& state_;
};

class MappingService final : public v1::Mapping::CallbackService {
 public:
  explicit MappingService(ServerState& state) : state_(state) {}
  grpc::ServerReadReactor<v1::MapStreamMessage>* MapStream(grpc::CallbackServerContext*, v1::MapResponse*) override;
  grpc::ServerUnaryReactor* MapFile(grpc::CallbackServerContext*, const v1::MapFileRequest*,
                                    v1::MapResponse*) override;

 private:
  ServerState& state_;
};

class ExecutionEngine;

/// The Execution service (docs/execution.md): controller streams and executions, over the engine
/// of execution_engine.h.
class ExecutionService final : public v1::Execution::CallbackService {
 public:
  explicit ExecutionService(ServerState& state);
  ~ExecutionService() override;
  /// Aborts running executions (with a stop) and ends every stream; before the server shuts down.
  void Shutdown();
  grpc::ServerBidiReactor<v1::ControllerMessage, v1::ServerMessage>* Connect(grpc::CallbackServerContext*) override;
  grpc::ServerUnaryReactor* Execute(grpc::CallbackServerContext*, const v1::ExecuteRequest*,
                                    v1::ExecuteResponse*) override;
  grpc::ServerUnaryReactor* GetExecution(grpc::CallbackServerContext*, const v1::GetExecutionRequest*,
                                         v1::GetExecutionResponse*) override;
  grpc::ServerWriteReactor<v1::ExecutionEvent>* WatchExecution(grpc::CallbackServerContext*,
                                                               const v1::WatchExecutionRequest*) override;
  grpc::ServerUnaryReactor* Stop(grpc::CallbackServerContext*, const v1::StopRequest*, v1::StopResponse*) override;
  grpc::ServerUnaryReactor* ListControllers(grpc::CallbackServerContext*, const v1::ListControllersRequest*,
                                            v1::ListControllersResponse*) override;

 private:
  ServerState& state_;
  std::unique_ptr<ExecutionEngine> engine_;
};

/// Fills a ModelSummary (synergies_service.cc; also used by Evaluation).
void ModelSummaryToProto(const ModelEntry& entry, v1::ModelSummary* out);

}  // namespace synergos::server
