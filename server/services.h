#pragma once
// The gRPC services: thin adapters that turn a request into core calls and the results into a
// response (docs/server.md). Each RPC body runs on the scheduler through ServeUnary (call.h).
// RPCs whose core is not built yet (Planning, Mapping, Synergies.Learn and SelectForTask) are not
// overridden: the generated base class answers UNIMPLEMENTED for them.

#include <map>
#include <memory>
#include <string>

#include "core/robot/robot_model.h"
#include "server/call.h"
#include "server/model_registry.h"
#include "server/scene_registry.h"
#include "synergos/v1/evaluation.grpc.pb.h"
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

/// Fills a ModelSummary (synergies_service.cc; also used by Evaluation).
void ModelSummaryToProto(const ModelEntry& entry, v1::ModelSummary* out);

}  // namespace synergos::server
