#include "server/server.h"

#include <grpcpp/ext/proto_server_reflection_plugin.h>
#include <grpcpp/health_check_service_interface.h>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <thread>

#include "core/common/error.h"
#include "core/common/hash.h"
#include "core/common/log.h"
#include "core/robot/robot_model.h"
#include "core/scene/scene.h"

namespace synergos::server {
namespace fs = std::filesystem;

SynergosServer::SynergosServer(ServerConfig config) : config_(std::move(config)) {}

SynergosServer::~SynergosServer() { Shutdown(); }

void SynergosServer::Load() {
  const fs::path robot_dir = fs::path(config_.robots_dir) / config_.robot;
  const std::string urdf = (robot_dir / (config_.robot + ".urdf")).string();
  const std::string groups = (robot_dir / (config_.robot + ".groups.xml")).string();
  if (!fs::exists(urdf)) throw NotFound("robots_dir: no robot description '" + urdf + "'");
  robot::RobotModelPtr model = robot::RobotModel::Load(urdf, groups);
  log::Info("robot '" + model->name() + "' loaded: " + std::to_string(model->num_variables()) + " joints, " +
            std::to_string(model->groups().size()) + " groups, description " + model->description_hash().substr(0, 12));

  scene::ScenePtr initial = scene::Scene::Empty();
  if (!config_.scene.empty()) {
    fs::path p = config_.scene;
    if (!fs::exists(p)) {
      p = robot_dir / "scenes" / config_.scene;
      if (!p.has_extension()) p += ".json";
    }
    if (!fs::exists(p)) throw NotFound("scene: no scene file '" + config_.scene + "'");
    initial = scene::Scene::Load(p.string());
    log::Info("scene '" + initial->name() + "' loaded: " + std::to_string(initial->objects().size()) + " objects");
  }
  collision::CollisionParams padding;
  padding.planning_margin = config_.planning_margin;
  padding.validation_margin = config_.validation_margin;

  RobotEntry entry;
  entry.model = model;
  entry.scenes = std::make_unique<SceneRegistry>(model, initial, padding, static_cast<std::size_t>(config_.scene_history));
  // Build the first collision world now: a robot description that FCL cannot take fails at start.
  entry.scenes->Current()->World();
  state_.default_robot = config_.robot;
  state_.robots_dir = config_.robots_dir;
  state_.data_dir = config_.data_dir;
  state_.robots.emplace(config_.robot, std::move(entry));

  const std::string defaults_dir = (robot_dir / "models").string();
  const std::string models_dir = config_.models_dir.empty() ? defaults_dir : config_.models_dir;
  state_.models = std::make_unique<ModelRegistry>(model, defaults_dir, models_dir);
  const ModelRegistry::LoadReport report = state_.models->Reload();
  for (const std::string& r : report.refused) log::Warn("model refused: " + r);
  log::Info(std::to_string(state_.models->size()) + " synergy models loaded (" + std::to_string(report.refused.size()) +
            " refused)");
}

void SynergosServer::Start() {
  Load();
  scheduler_ = std::make_unique<Scheduler>(static_cast<std::size_t>(config_.worker_threads),
                                           static_cast<std::size_t>(config_.queue_limit));
  state_.runtime.scheduler = scheduler_.get();
  // The planning pool has as many threads as the cores (or worker_threads): every Plan call races
  // its instances here, so concurrent plans share the cores instead of oversubscribing them.
  state_.planning_pool = std::make_unique<planning::ThreadPool>(static_cast<std::size_t>(config_.worker_threads));
  state_.runtime.default_deadline_s = config_.default_deadline_s;
  state_.runtime.bearer_token = config_.bearer_token;

  robot_service_ = std::make_unique<RobotService>(state_);
  scene_service_ = std::make_unique<SceneService>(state_);
  synergies_service_ = std::make_unique<SynergiesService>(state_);
  evaluation_service_ = std::make_unique<EvaluationService>(state_);
  planning_service_ = std::make_unique<PlanningService>(state_);
  mapping_service_ = std::make_unique<MappingService>(state_);
  execution_service_ = std::make_unique<ExecutionService>(state_);

  grpc::EnableDefaultHealthCheckService(true);
  if (config_.reflection) grpc::reflection::InitProtoReflectionServerBuilderPlugin();

  std::shared_ptr<grpc::ServerCredentials> credentials;
  if (config_.tls.enabled()) {
    grpc::SslServerCredentialsOptions ssl(
        config_.tls.require_client_cert ? GRPC_SSL_REQUEST_AND_REQUIRE_CLIENT_CERTIFICATE_AND_VERIFY
        : config_.tls.client_ca_file.empty() ? GRPC_SSL_DONT_REQUEST_CLIENT_CERTIFICATE
                                             : GRPC_SSL_REQUEST_CLIENT_CERTIFICATE_AND_VERIFY);
    if (!config_.tls.client_ca_file.empty()) ssl.pem_root_certs = ReadFile(config_.tls.client_ca_file);
    ssl.pem_key_cert_pairs.push_back({ReadFile(config_.tls.key_file), ReadFile(config_.tls.cert_file)});
    credentials = grpc::SslServerCredentials(ssl);
  } else {
    credentials = grpc::InsecureServerCredentials();
  }

  grpc::ServerBuilder builder;
  builder.AddListeningPort(config_.listen, credentials, &port_);
  builder.SetMaxReceiveMessageSize(config_.max_message_bytes);
  builder.SetMaxSendMessageSize(config_.max_message_bytes);
  builder.AddChannelArgument(GRPC_ARG_MAX_CONCURRENT_STREAMS, config_.max_concurrent_streams);
  builder.RegisterService(robot_service_.get());
  builder.RegisterService(scene_service_.get());
  builder.RegisterService(synergies_service_.get());
  builder.RegisterService(evaluation_service_.get());
  builder.RegisterService(planning_service_.get());
  builder.RegisterService(mapping_service_.get());
  builder.RegisterService(execution_service_.get());
  server_ = builder.BuildAndStart();
  if (!server_ || port_ == 0) {
    throw std::runtime_error("cannot listen on '" + config_.listen + "' (address in use or not valid)");
  }
  state_.runtime.ready = true;
  server_->GetHealthCheckService()->SetServingStatus(true);
  log::Info("synergosd listening on " + config_.listen + " (port " + std::to_string(port_) + ", " +
            (config_.tls.enabled() ? (config_.tls.require_client_cert ? "mutual TLS" : "TLS") : "plaintext") +
            ", " + std::to_string(scheduler_->num_threads()) + " workers, queue " +
            std::to_string(scheduler_->queue_limit()) + ", " + std::to_string(state_.planning_pool->size()) +
            " planning threads" + (config_.bearer_token.empty() ? "" : ", bearer token") +
            (config_.reflection ? ", reflection" : "") + ")");

  if (!config_.port_file.empty()) {
    // Written to a temporary name and renamed, so that a reader never sees half a number.
    const std::string tmp = config_.port_file + ".tmp";
    {
      std::ofstream out(tmp);
      out << port_ << "\n";
    }
    fs::rename(tmp, config_.port_file);
  }
}

void SynergosServer::Shutdown() {
  if (shut_down_ || !server_) return;
  shut_down_ = true;
  log::Info("shutting down: draining calls for up to " + std::to_string(config_.shutdown_drain_s) + " s");
  state_.runtime.draining = true;
  server_->GetHealthCheckService()->SetServingStatus(false);
  // The drain waits for the calls (running and queued on the scheduler), not for the clients'
  // connections: grpc::Server::Shutdown(deadline) also waits until every client has closed its
  // channel after the GOAWAY, which idle clients that keep their channels open do only when the
  // deadline forces them (seconds of a stopped server doing nothing). So: wait for the work, then
  // shut gRPC down at once; calls still running then are cancelled and their tokens stop the work.
  const auto until = std::chrono::steady_clock::now() +
                     std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                         std::chrono::duration<double>(config_.shutdown_drain_s));
  while ((scheduler_->running() > 0 || scheduler_->queued() > 0) && std::chrono::steady_clock::now() < until) {
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  // Executions end with a stop and the controller and watch streams finish before gRPC shuts down
  // (their reactors must be finished for Wait to return).
  execution_service_->Shutdown();
  server_->Shutdown(std::chrono::system_clock::now());
  scheduler_->Shutdown();
  server_->Wait();
  log::Info("synergosd stopped");
}

}  // namespace synergos::server
