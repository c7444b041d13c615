#pragma once
// The connection of one `synergos` invocation: the global options, the channel (TLS or not), the
// call contexts (deadline, bearer token) and the mapping from gRPC status codes to exit codes.

#include <grpcpp/grpcpp.h>

#include <memory>
#include <stdexcept>
#include <string>

#include "grpc/health/v1/health.grpc.pb.h"
#include "synergos/v1/evaluation.grpc.pb.h"
#include "synergos/v1/execution.grpc.pb.h"
#include "synergos/v1/mapping.grpc.pb.h"
#include "synergos/v1/planning.grpc.pb.h"
#include "synergos/v1/robot.grpc.pb.h"
#include "synergos/v1/scene.grpc.pb.h"
#include "synergos/v1/synergies.grpc.pb.h"

namespace synergos::cli {

namespace v1 = synergos::v1;

/// Exit codes of every subcommand (docs/cli.md, `synergos --help`).
enum ExitCode : int {
  kExitOk = 0,             // the call succeeded and its result is the wanted one
  kExitNegative = 1,       // the call succeeded, the result is negative (no path, collision, ...)
  kExitUsage = 2,          // bad command line or request file; nothing was sent
  kExitRefused = 3,        // INVALID_ARGUMENT, NOT_FOUND, FAILED_PRECONDITION, ALREADY_EXISTS, OUT_OF_RANGE
  kExitUnavailable = 4,    // UNAVAILABLE, DEADLINE_EXCEEDED: server down, unreachable or too slow
  kExitUnimplemented = 5,  // UNIMPLEMENTED: this server does not serve the RPC (yet)
  kExitExhausted = 6,      // RESOURCE_EXHAUSTED: queue full or message too large
  kExitAuth = 7,           // UNAUTHENTICATED, PERMISSION_DENIED
  kExitCancelled = 8,      // CANCELLED
  kExitInternal = 9,       // INTERNAL, UNKNOWN, DATA_LOSS, ABORTED and anything else
};

int ExitCodeFor(grpc::StatusCode code);
std::string StatusCodeName(grpc::StatusCode code);

/// A command line or request file the client cannot use (exit 2, nothing sent).
class UsageError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// A call the server answered with a non-OK status.
class RpcError : public std::runtime_error {
 public:
  RpcError(std::string rpc, grpc::Status status);
  const std::string& rpc() const { return rpc_; }
  const grpc::Status& status() const { return status_; }

 private:
  std::string rpc_;
  grpc::Status status_;
};

/// Options shared by every subcommand (flags before or after the subcommand name).
struct GlobalOptions {
  std::string server = "127.0.0.1:50051";
  double timeout_s = 0.0;  // call deadline, s; 0: none (the server's default deadline applies)
  std::string request_id;  // empty: the server assigns one
  std::string token;       // bearer token; empty: none
  std::string token_file;  // file holding the bearer token
  bool tls = false;        // TLS with the system's roots (implied by --ca, --cert, --key)
  std::string ca_file;     // PEM roots that sign the server's certificate
  std::string cert_file;   // client certificate chain (PEM), for mutual TLS
  std::string key_file;    // client private key (PEM), for mutual TLS
  std::string tls_server_name;  // name checked against the server certificate instead of the host
  std::string robot;       // robot name; empty: the server's default robot
  bool json = false;       // machine-readable output
  bool verbose = false;    // also print request ids and server times
  bool progress = true;    // live progress line on a terminal
};

class Session {
 public:
  explicit Session(GlobalOptions* options) : options_(options) {}

  const GlobalOptions& options() const { return *options_; }
  bool json() const { return options_->json; }

  /// A context for one call: the deadline (--timeout), the bearer token; `wait_for_ready` waits for
  /// the connection instead of failing at once while the server is unreachable.
  std::unique_ptr<grpc::ClientContext> Context(bool wait_for_ready = false) const;

  /// Sets the request id (--request-id) of any API request; without it a request file's id is kept.
  template <typename Request>
  void Header(Request* request) const {
    if (!options_->request_id.empty()) request->mutable_header()->set_request_id(options_->request_id);
  }

  /// Runs one unary call; throws RpcError naming `rpc` when the status is not OK.
  template <typename Response, typename Fn>
  Response Call(const std::string& rpc, Fn&& fn) {
    auto ctx = Context();
    Response response;
    const grpc::Status status = fn(ctx.get(), &response);
    if (!status.ok()) throw RpcError(rpc, status);
    return response;
  }

  v1::Robot::Stub& robot();
  v1::Scene::Stub& scene();
  v1::Planning::Stub& planning();
  v1::Mapping::Stub& mapping();
  v1::Synergies::Stub& synergies();
  v1::Evaluation::Stub& evaluation();
  v1::Execution::Stub& execution();
  grpc::health::v1::Health::Stub& health();

 private:
  const std::shared_ptr<grpc::Channel>& channel();
  std::string Token() const;

  GlobalOptions* options_;
  std::shared_ptr<grpc::Channel> channel_;
  mutable std::string token_;
  mutable bool token_read_ = false;
  std::unique_ptr<v1::Robot::Stub> robot_;
  std::unique_ptr<v1::Scene::Stub> scene_;
  std::unique_ptr<v1::Planning::Stub> planning_;
  std::unique_ptr<v1::Mapping::Stub> mapping_;
  std::unique_ptr<v1::Synergies::Stub> synergies_;
  std::unique_ptr<v1::Evaluation::Stub> evaluation_;
  std::unique_ptr<v1::Execution::Stub> execution_;
  std::unique_ptr<grpc::health::v1::Health::Stub> health_;
};

}  // namespace synergos::cli
