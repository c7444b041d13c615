#pragma once
// The gRPC reactors of the Execution service: a controller's bidirectional Connect stream and a
// WatchExecution stream. Each keeps one write in flight (StreamWriter) and is shared by gRPC and the
// engine: it is deleted when both have let go (Release).

#include <grpcpp/grpcpp.h>

#include <atomic>
#include <string>

#include "server/call.h"
#include "server/stream_writer.h"
#include "synergos/v1/execution.grpc.pb.h"

namespace synergos::server {

class ExecutionEngine;

class ControllerStream final : public grpc::ServerBidiReactor<v1::ControllerMessage, v1::ServerMessage> {
 public:
  ControllerStream(ExecutionEngine* engine, Runtime* runtime, grpc::CallbackServerContext* context);

  void OnReadDone(bool ok) override;
  void OnWriteDone(bool ok) override {
    if (!ok) closed_ = true;
    writer_.OnWriteDone(ok);
  }
  void OnCancel() override { closed_ = true; }
  void OnDone() override { Release(); }
  void Release() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }

  /// Queues a message (dropped once the stream is closed or finishing).
  void Send(v1::ServerMessage message);
  /// Ends the stream with `status` after the queued messages. Idempotent.
  void End(const grpc::Status& status) { writer_.End(status); }
  /// The controller ended the stream, it broke, or it was cancelled.
  bool closed() const { return closed_.load(); }
  bool registered() const { return registered_.load(); }
  const std::string& request_id() const { return call_.request_id; }

 private:
  ExecutionEngine* engine_;
  Runtime* runtime_;
  grpc::CallbackServerContext* context_;
  Call call_;
  v1::ControllerMessage in_;
  StreamWriter<ControllerStream, v1::ServerMessage> writer_{this};
  std::atomic<bool> closed_{false};
  std::atomic<bool> registered_{false};
  std::atomic<int> refs_{2};
};

class WatchStream final : public grpc::ServerWriteReactor<v1::ExecutionEvent> {
 public:
  Call call;

  void OnWriteDone(bool ok) override { writer_.OnWriteDone(ok); }
  void OnCancel() override { cancelled_ = true; }
  void OnDone() override { Release(); }
  void Release() {
    if (refs_.fetch_sub(1) == 1) delete this;
  }
  /// Queues an event; `last` ends the stream with OK after it. A newer non-final event replaces a
  /// waiting one.
  void Push(v1::ExecutionEvent event, bool last);
  void End(const grpc::Status& status) { writer_.End(status); }
  bool cancelled() const { return cancelled_.load(); }

 private:
  StreamWriter<WatchStream, v1::ExecutionEvent> writer_{this};
  std::atomic<bool> cancelled_{false};
  std::atomic<int> refs_{2};
};

}  // namespace synergos::server
