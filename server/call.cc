#include "server/call.h"

#include <algorithm>
#include <cstdio>

#include "core/common/error.h"
#include "core/common/log.h"

namespace synergos::server {
namespace {

using Clock = std::chrono::steady_clock;

bool ValidRequestId(const std::string& id) {
  if (id.empty() || id.size() > 128) return false;
  for (const char ch : id) {
    const bool ok = (ch >= 'a' && ch <= 'z') || (ch >= 'A' && ch <= 'Z') || (ch >= '0' && ch <= '9') ||
                    ch == '.' || ch == '_' || ch == ':' || ch == '-';
    if (!ok) return false;
  }
  return true;
}

// Constant-time comparison, so that the token cannot be guessed from response times.
bool SameSecret(const std::string& a, const std::string& b) {
  unsigned char diff = a.size() == b.size() ? 0 : 1;
  for (std::size_t i = 0; i < a.size(); ++i) diff |= static_cast<unsigned char>(a[i] ^ b[i % (b.size() + 1)]);
  return diff == 0;
}

std::string Millis(Clock::duration d) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3f ms", std::chrono::duration<double, std::milli>(d).count());
  return buf;
}

}  // namespace

void Call::CheckStop() const {
  if (token.IsCancelled()) throw CallError(grpc::StatusCode::CANCELLED, method + ": the call was cancelled");
  if (token.IsExpired()) {
    throw CallError(grpc::StatusCode::DEADLINE_EXCEEDED, method + ": the call's deadline passed");
  }
}

void LogRefusal(const Call& call, const grpc::Status& status) {
  log::Info("[" + (call.request_id.empty() ? std::string("-") : call.request_id) + "] " + call.method + " " +
            StatusCodeName(status.error_code()) + ": " + status.error_message());
}

grpc::Status AdmitCall(Runtime& runtime, grpc::CallbackServerContext* context, const v1::RequestHeader& header,
                       Call& call) {
  call.received = Clock::now();
  auto reject = [&](grpc::StatusCode code, const std::string& message) {
    grpc::Status status(code, message);
    LogRefusal(call, status);
    return status;
  };
  if (header.request_id().empty()) {
    call.request_id = "srv-" + std::to_string(runtime.next_request.fetch_add(1));
  } else if (!ValidRequestId(header.request_id())) {
    return reject(grpc::StatusCode::INVALID_ARGUMENT,
                  "header.request_id: expected 1 to 128 characters of [A-Za-z0-9._:-], got '" +
                      header.request_id().substr(0, 160) + "'");
  } else {
    call.request_id = header.request_id();
  }
  if (runtime.draining.load()) {
    return reject(grpc::StatusCode::UNAVAILABLE, "the server is shutting down; retry on another instance");
  }
  if (!runtime.ready.load()) return reject(grpc::StatusCode::UNAVAILABLE, "the server is starting");
  if (!runtime.bearer_token.empty()) {
    const auto& md = context->client_metadata();
    const auto it = md.find("authorization");
    const std::string given = it == md.end() ? std::string() : std::string(it->second.data(), it->second.size());
    if (!SameSecret(given, "Bearer " + runtime.bearer_token)) {
      return reject(grpc::StatusCode::UNAUTHENTICATED,
                    it == md.end() ? "expected metadata 'authorization: Bearer <token>'"
                                   : "the bearer token is not valid");
    }
  }
  // The call's deadline, or the configured default for a call without one.
  const auto deadline = context->deadline();
  const auto now_system = std::chrono::system_clock::now();
  double remaining_s = runtime.default_deadline_s;
  if (deadline < now_system + std::chrono::hours(24 * 365)) {
    remaining_s = std::chrono::duration<double>(deadline - now_system).count();
  }
  call.token.SetTimeout(std::max(0.0, remaining_s));
  return grpc::Status::OK;
}

grpc::Status RunCall(Call& call, v1::ResponseHeader* response_header, const std::function<void(Call&)>& work) {
  const Clock::time_point started = Clock::now();
  grpc::Status status;
  try {
    if (call.token.IsCancelled()) {
      throw CallError(grpc::StatusCode::CANCELLED, call.method + ": the call was cancelled while queued");
    }
    if (call.token.IsExpired()) {
      throw CallError(grpc::StatusCode::DEADLINE_EXCEEDED,
                      call.method + ": the deadline passed before the call could start (queued " +
                          Millis(started - call.received) + ")");
    }
    work(call);
  } catch (...) {
    status = ToGrpcStatus(std::current_exception(), call.request_id);
  }
  const Clock::time_point done = Clock::now();
  if (response_header != nullptr) {
    response_header->set_request_id(call.request_id);
    response_header->set_server_time_s(std::chrono::duration<double>(done - started).count());
    response_header->set_queue_time_s(std::chrono::duration<double>(started - call.received).count());
    response_header->set_server_version(SYNERGOS_VERSION);
  }
  const std::string line = "[" + call.request_id + "] " + call.method + " " + StatusCodeName(status.error_code()) +
                           " in " + Millis(done - call.received) +
                           (status.ok() ? std::string() : ": " + status.error_message());
  if (status.ok()) {
    log::Debug(line);
  } else if (status.error_code() == grpc::StatusCode::INTERNAL) {
    log::Error(line);
  } else {
    log::Info(line);
  }
  return status;
}

grpc::Status QueueRefusal(Runtime& runtime, const Call& call) {
  grpc::Status status =
      runtime.draining.load()
          ? grpc::Status(grpc::StatusCode::UNAVAILABLE, "the server is shutting down")
          : grpc::Status(grpc::StatusCode::RESOURCE_EXHAUSTED,
                         "the scheduler queue is full (" + std::to_string(runtime.scheduler->queue_limit()) +
                             " calls waiting); retry later");
  LogRefusal(call, status);
  return status;
}

grpc::ServerUnaryReactor* ServeUnaryImpl(Runtime& runtime, grpc::CallbackServerContext* context,
                                         const char* method, const v1::RequestHeader& header,
                                         v1::ResponseHeader* response_header,
                                         std::function<void(Call&)> work) {
  auto* reactor = new UnaryCallReactor();
  Call& call = reactor->call;
  call.method = method;
  const grpc::Status admitted = AdmitCall(runtime, context, header, call);
  if (!admitted.ok()) {
    reactor->Finish(admitted);
    return reactor;
  }
  const bool queued = runtime.scheduler->TrySubmit([reactor, response_header, work = std::move(work)] {
    reactor->Finish(RunCall(reactor->call, response_header, work));
  });
  if (!queued) reactor->Finish(QueueRefusal(runtime, call));
  return reactor;
}

}  // namespace synergos::server
