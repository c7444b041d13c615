#pragma once
// One unary call's life on the server (docs/server.md, "Calls"): admission (shutdown, readiness,
// bearer token, request id), the deadline (the call's own or the configured default) and a
// CancellationToken that the call's cancellation reaches through the reactor's OnCancel, the work
// on the scheduler, one status conversion (status.h) and one log line with the request id.

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <chrono>
#include <functional>
#include <memory>
#include <string>

#include "core/planning/cancel.h"
#include "server/scheduler.h"
#include "server/status.h"
#include "synergos/v1/common.pb.h"

namespace synergos::server {

/// What every service needs of the server around it.
struct Runtime {
  Scheduler* scheduler = nullptr;
  double default_deadline_s = 30.0;
  std::string bearer_token;            ///< empty: no authentication
  std::atomic<bool> ready{false};      ///< robots and models loaded
  std::atomic<bool> draining{false};   ///< shutdown started: new calls get UNAVAILABLE
  std::atomic<std::uint64_t> next_request{1};
};

/// The state of one call that its work sees.
struct Call {
  std::string method;      ///< e.g. "Robot.GetRobot"
  std::string request_id;
  /// Stops when the client cancels, the deadline passes, or the server shuts down.
  planning::CancellationToken token;
  std::chrono::steady_clock::time_point received;

  /// @throws CallError DEADLINE_EXCEEDED or CANCELLED when the token says stop; long work calls it
  /// between steps.
  void CheckStop() const;
};

/// The unary reactor of every call: OnCancel cancels the call's token, OnDone frees it.
class UnaryCallReactor : public grpc::ServerUnaryReactor {
 public:
  void OnCancel() override { call.token.Cancel(); }
  void OnDone() override { delete this; }
  Call call;
};

/// Admission (request id, shutdown, readiness, bearer token) and the deadline: fills `call` (its
/// request id, received time and token) and returns OK, or the status to answer with (logged).
grpc::Status AdmitCall(Runtime& runtime, grpc::CallbackServerContext* context, const v1::RequestHeader& header,
                       Call& call);

/// Runs `work` on the calling thread (a scheduler worker): refuses a call cancelled or expired
/// while queued, converts exceptions (status.h), fills `response_header` (may be null) and writes
/// the call's log line. Returns the call's status.
grpc::Status RunCall(Call& call, v1::ResponseHeader* response_header, const std::function<void(Call&)>& work);

/// The status of a call that found the scheduler's queue full (or the server shutting down),
/// logged.
grpc::Status QueueRefusal(Runtime& runtime, const Call& call);

/// Logs a refused call with its status (one info line).
void LogRefusal(const Call& call, const grpc::Status& status);

/// Admits a call and runs `work` on the scheduler; `work` fills `response` (its header is filled
/// here) or throws. Returns the reactor that gRPC's callback API expects.
grpc::ServerUnaryReactor* ServeUnaryImpl(Runtime& runtime, grpc::CallbackServerContext* context,
                                         const char* method, const v1::RequestHeader& header,
                                         v1::ResponseHeader* response_header,
                                         std::function<void(Call&)> work);

template <typename Request, typename Response, typename Work>
grpc::ServerUnaryReactor* ServeUnary(Runtime& runtime, grpc::CallbackServerContext* context,
                                     const char* method, const Request* request, Response* response,
                                     Work work) {
  return ServeUnaryImpl(runtime, context, method, request->header(), response->mutable_header(),
                        [request, response, work](Call& call) { work(call, *request, *response); });
}

}  // namespace synergos::server
