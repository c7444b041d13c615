#include "server/execution_streams.h"

#include "server/execution_engine.h"

namespace synergos::server {

ControllerStream::ControllerStream(ExecutionEngine* engine, Runtime* runtime,
                                   grpc::CallbackServerContext* context)
    : engine_(engine), runtime_(runtime), context_(context) {
  call_.method = "Execution.Connect";
  StartRead(&in_);
}

void ControllerStream::OnReadDone(bool ok) {
  if (!ok) {
    closed_ = true;
    return;
  }
  if (!registered_) {
    if (in_.message_case() != v1::ControllerMessage::kRegister) {
      closed_ = true;
      End(grpc::Status(grpc::StatusCode::INVALID_ARGUMENT,
                       "register: the first message of a controller stream must be 'register'"));
      return;
    }
    grpc::Status status = AdmitCall(*runtime_, context_, in_.register_().header(), call_);
    if (status.ok()) status = engine_->Register(this, in_.register_(), call_.request_id);
    if (!status.ok()) {
      LogRefusal(call_, status);
      closed_ = true;
      End(status);
      return;
    }
    registered_ = true;
  } else {
    engine_->OnMessage(this, in_);
  }
  std::lock_guard<std::recursive_mutex> lock(writer_.mutex());
  if (!writer_.finishing()) StartRead(&in_);  // no operation may start after Finish
}

void ControllerStream::Send(v1::ServerMessage message) {
  if (!closed_) writer_.Push(std::move(message));
}

void WatchStream::Push(v1::ExecutionEvent event, bool last) {
  const auto state = event.status().state();
  std::lock_guard<std::recursive_mutex> lock(writer_.mutex());
  writer_.Push(std::move(event),
               [state](const v1::ExecutionEvent& waiting) { return waiting.status().state() == state; });
  if (last) writer_.End(grpc::Status::OK);
}

}  // namespace synergos::server
