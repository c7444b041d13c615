#pragma once
// The gRPC reactors of the Execution service: a controller's bidirectional Connect stream and a
// WatchExecution stream. Each keeps one write in flight (StartWrite -> OnWriteDone -> next) and is
// shared by gRPC and the engine: it is deleted when both have let go (Release).

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <deque>
#include <mutex>
#include <string>

#include "server/call.h"
#include "synergos/v1/execution.grpc.pb.h"

namespace synergos::server {

class ExecutionEngine;

class ControllerStream final : public grpc::ServerBidiReactor<v1::ControllerMessage, v1::ServerMessage> {
 public:
  ControllerStream(ExecutionEngine* engine, Runtime* runtime, grpc::CallbackServerContext* context);

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override;
  void OnCancel() override { closed_ = true; }
  void OnDone() override { Release(); }
  void Release() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }

  /// Queues a message (dropped once the stream is closed or finishing).
  void Send(v1::ServerMessage message);
  /// Ends the stream with `status` after the queued messages. Idempotent.
  void End(const grpc::Status& status);
  /// The controller ended the stream, it broke, or it was cancelled.
  bool closed() const { return closed_.load(); }
  bool registered() const { return registered_.load(); }
  const std::string& request_id() const { return call_.request_id; }

 private:
  void WriteNextLocked();

  ExecutionEngine* engine_;
  Runtime* runtime_;
  grpc::CallbackServerContext* context_;
  Call call_;
  v1::ControllerMessage in_;
  std::recursive_mutex mutex_;
  std::deque<v1::ServerMessage> pending_;
  v1::ServerMessage current_;
  bool writing_ = false, finishing_ = false, finished_ = false;
  grpc::Status final_status_;
  std::atomic<bool> closed_{false};
  std::atomic<bool> registered_{false};
  std::atomic<int> refs_{2};
};

class WatchStream final : public grpc::ServerWriteReactor<v1::ExecutionEvent> {
 public:
  Call call;

  void OnWriteDone(bool ok) override;
  void OnCancel() override { cancelled_ = true; }
  void OnDone() override { Release(); }
  void Release() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }
  /// Queues an event; `last` ends the stream with OK after it. A newer non-final event replaces a
  /// waiting one.
  void Push(v1::ExecutionEvent event, bool last);
  void End(const grpc::Status& status);
  bool cancelled() const { return cancelled_.load(); }

 private:
  void WriteNextLocked();

  std::recursive_mutex mutex_;
  std::deque<v1::ExecutionEvent> pending_;
  v1::ExecutionEvent current_;
  bool writing_ = false, finishing_ = false, finished_ = false, broken_ = false;
  grpc::Status final_status_;
  std::atomic<bool> cancelled_{false};
  std::atomic<int> refs_{2};
};

}  // namespace synergos::server
