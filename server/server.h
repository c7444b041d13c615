#pragma once
// synergosd's server object: loads the robot, its scene and the models, builds the gRPC server from
// the configuration (listening address, TLS, limits, health, reflection) and drains it at shutdown
// (docs/server.md).

#include <grpcpp/grpcpp.h>

#include <memory>

#include "server/config.h"
#include "server/services.h"

namespace synergos::server {

class SynergosServer {
 public:
  explicit SynergosServer(ServerConfig config);
  ~SynergosServer();

  /// Loads everything, then listens; health reports SERVING once Start returns.
  /// @throws InvalidArgument / NotFound for a bad configuration or robot description,
  ///         std::runtime_error when the address cannot be bound.
  void Start();
  /// Refuses new calls (UNAVAILABLE), reports NOT_SERVING, lets running calls finish for
  /// shutdown_drain_s, then cancels what is left and stops the workers. Idempotent.
  void Shutdown();
  int port() const { return port_; }

 private:
  void Load();

  ServerConfig config_;
  ServerState state_;
  std::unique_ptr<Scheduler> scheduler_;
  std::unique_ptr<RobotService> robot_service_;
  std::unique_ptr<SceneService> scene_service_;
  std::unique_ptr<SynergiesService> synergies_service_;
  std::unique_ptr<EvaluationService> evaluation_service_;
  std::unique_ptr<PlanningService> planning_service_;
  std::unique_ptr<MappingService> mapping_service_;
  std::unique_ptr<ExecutionService> execution_service_;
  std::unique_ptr<grpc::Server> server_;
  int port_ = 0;
  bool shut_down_ = false;
};

}  // namespace synergos::server
