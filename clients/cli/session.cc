#include "cli/session.h"

#include <absl/status/status.h>
#include <chrono>

#include "cli/request_file.h"

namespace synergos::cli {

int ExitCodeFor(grpc::StatusCode code) {
  switch (code) {
    case grpc::StatusCode::OK:
      return kExitOk;
    case grpc::StatusCode::INVALID_ARGUMENT:
    case grpc::StatusCode::NOT_FOUND:
    case grpc::StatusCode::FAILED_PRECONDITION:
    case grpc::StatusCode::ALREADY_EXISTS:
    case grpc::StatusCode::OUT_OF_RANGE:
      return kExitRefused;
    case grpc::StatusCode::UNAVAILABLE:
    case grpc::StatusCode::DEADLINE_EXCEEDED:
      return kExitUnavailable;
    case grpc::StatusCode::UNIMPLEMENTED:
      return kExitUnimplemented;
    case grpc::StatusCode::RESOURCE_EXHAUSTED:
      return kExitExhausted;
    case grpc::StatusCode::UNAUTHENTICATED:
    case grpc::StatusCode::PERMISSION_DENIED:
      return kExitAuth;
    case grpc::StatusCode::CANCELLED:
      return kExitCancelled;
    default:
      return kExitInternal;
  }
}

std::string StatusCodeName(grpc::StatusCode code) {
  // gRPC's codes are absl's codes, value for value.
  std::string name = absl::StatusCodeToString(static_cast<absl::StatusCode>(code));
  return name.empty() ? "UNKNOWN" : name;
}

RpcError::RpcError(std::string rpc, grpc::Status status)
    : std::runtime_error(rpc + ": " + StatusCodeName(status.error_code()) + ": " + status.error_message()),
      rpc_(std::move(rpc)),
      status_(std::move(status)) {}

std::string Session::Token() const {
  if (!token_read_) {
    token_read_ = true;
    token_ = options_->token;
    if (token_.empty() && !options_->token_file.empty()) {
      token_ = ReadFile(options_->token_file, "--token-file");
      while (!token_.empty() && (token_.back() == '\n' || token_.back() == '\r' || token_.back() == ' ')) {
        token_.pop_back();
      }
      if (token_.empty()) throw UsageError("--token-file " + options_->token_file + ": the file is empty");
    }
  }
  return token_;
}

std::unique_ptr<grpc::ClientContext> Session::Context(bool wait_for_ready) const {
  auto ctx = std::make_unique<grpc::ClientContext>();
  if (options_->timeout_s > 0.0) {
    ctx->set_deadline(std::chrono::system_clock::now() +
                      std::chrono::duration_cast<std::chrono::system_clock::duration>(
                          std::chrono::duration<double>(options_->timeout_s)));
  }
  const std::string token = Token();
  if (!token.empty()) ctx->AddMetadata("authorization", "Bearer " + token);
  ctx->set_wait_for_ready(wait_for_ready);
  return ctx;
}

const std::shared_ptr<grpc::Channel>& Session::channel() {
  if (channel_) return channel_;
  const GlobalOptions& o = *options_;
  grpc::ChannelArguments args;
  // NOTE: gRPC's default receive limit (4 MiB) would cut large scenes, models and mapped recordings
  // short; the server bounds its messages itself (limits.max_message_bytes).
  args.SetMaxReceiveMessageSize(512 * 1024 * 1024);
  std::shared_ptr<grpc::ChannelCredentials> creds;
  const bool tls = o.tls || !o.ca_file.empty() || !o.cert_file.empty() || !o.key_file.empty();
  if (tls) {
    if (o.cert_file.empty() != o.key_file.empty()) {
      throw UsageError("mutual TLS needs both --cert and --key (given: " +
                       std::string(o.cert_file.empty() ? "--key" : "--cert") + " only)");
    }
    grpc::SslCredentialsOptions ssl;
    if (!o.ca_file.empty()) ssl.pem_root_certs = ReadFile(o.ca_file, "--ca");
    if (!o.cert_file.empty()) ssl.pem_cert_chain = ReadFile(o.cert_file, "--cert");
    if (!o.key_file.empty()) ssl.pem_private_key = ReadFile(o.key_file, "--key");
    creds = grpc::SslCredentials(ssl);
    if (!o.tls_server_name.empty()) args.SetSslTargetNameOverride(o.tls_server_name);
  } else {
    creds = grpc::InsecureChannelCredentials();
  }
  if (o.server.empty()) throw UsageError("--server: expected HOST:PORT, got an empty address");
  channel_ = grpc::CreateCustomChannel(o.server, creds, args);
  return channel_;
}

v1::Robot::Stub& Session::robot() {
  if (!robot_) robot_ = v1::Robot::NewStub(channel());
  return *robot_;
}
v1::Scene::Stub& Session::scene() {
  if (!scene_) scene_ = v1::Scene::NewStub(channel());
  return *scene_;
}
v1::Planning::Stub& Session::planning() {
  if (!planning_) planning_ = v1::Planning::NewStub(channel());
  return *planning_;
}
v1::Mapping::Stub& Session::mapping() {
  if (!mapping_) mapping_ = v1::Mapping::NewStub(channel());
  return *mapping_;
}
v1::Synergies::Stub& Session::synergies() {
  if (!synergies_) synergies_ = v1::Synergies::NewStub(channel());
  return *synergies_;
}
v1::Execution::Stub& Session::execution() {
  if (!execution_) execution_ = v1::Execution::NewStub(channel());
  return *execution_;
}

v1::Evaluation::Stub& Session::evaluation() {
  if (!evaluation_) evaluation_ = v1::Evaluation::NewStub(channel());
  return *evaluation_;
}
grpc::health::v1::Health::Stub& Session::health() {
  if (!health_) health_ = grpc::health::v1::Health::NewStub(channel());
  return *health_;
}

}  // namespace synergos::cli
