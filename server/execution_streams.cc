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
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (!finishing_) StartRead(&in_);  // no operation may start after Finish
}

void ControllerStream::OnWriteDone(bool ok) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  writing_ = false;
  if (!ok) {
    closed_ = true;
    pending_.clear();
  }
  WriteNextLocked();
}

void ControllerStream::Send(v1::ServerMessage message) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (closed_ || finishing_) return;
  pending_.push_back(std::move(message));
  WriteNextLocked();
}

void ControllerStream::End(const grpc::Status& status) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (finishing_) return;
  finishing_ = true;
  final_status_ = status;
  WriteNextLocked();
}

void ControllerStream::WriteNextLocked() {
  if (writing_ || finished_) return;
  if (!pending_.empty()) {
    current_ = std::move(pending_.front());
    pending_.pop_front();
    writing_ = true;
    StartWrite(&current_);
    return;
  }
  if (finishing_) {
    finished_ = true;
    Finish(final_status_);
  }
}

void WatchStream::OnWriteDone(bool ok) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  writing_ = false;
  if (!ok) {
    broken_ = true;
    pending_.clear();
  }
  WriteNextLocked();
}

void WatchStream::Push(v1::ExecutionEvent event, bool last) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (finishing_) return;
  if (!broken_) {
    if (!pending_.empty() && pending_.back().status().state() == event.status().state()) {
      pending_.back() = std::move(event);
    } else {
      pending_.push_back(std::move(event));
    }
  }
  if (last) {
    finishing_ = true;
    final_status_ = grpc::Status::OK;
  }
  WriteNextLocked();
}

void WatchStream::End(const grpc::Status& status) {
  std::lock_guard<std::recursive_mutex> lock(mutex_);
  if (finishing_) return;
  finishing_ = true;
  final_status_ = status;
  WriteNextLocked();
}

void WatchStream::WriteNextLocked() {
  if (writing_ || finished_) return;
  if (!pending_.empty() && !broken_) {
    current_ = std::move(pending_.front());
    pending_.pop_front();
    writing_ = true;
    StartWrite(&current_);
    return;
  }
  if (finishing_) {
    finished_ = true;
    Finish(final_status_);
  }
}

}  // namespace synergos::server
