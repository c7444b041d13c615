#pragma once
// The write side shared by the server-streaming reactors (Execution.Connect, WatchExecution,
// PlanWithProgress): one write in flight (StartWrite -> OnWriteDone -> next), queued messages
// written in order, Finish exactly once after the last of them, and nothing started after Finish.

#include <grpcpp/grpcpp.h>

#include <deque>
#include <mutex>
#include <utility>

namespace synergos::server {

/// `Reactor` is the gRPC reactor that owns this writer (its StartWrite and Finish are called);
/// `Message` its response type. Every member takes mutex(), which is recursive so that a reactor
/// may hold it across several calls.
template <class Reactor, class Message>
class StreamWriter {
 public:
  explicit StreamWriter(Reactor* reactor) : reactor_(reactor) {}

  std::recursive_mutex& mutex() { return mutex_; }

  /// Queues `message` unless the stream is finishing or a write failed; when `replaces(waiting)` is
  /// true for the last waiting message, `message` takes its place. Returns whether it was queued.
  template <class Replaces>
  bool Push(Message message, Replaces&& replaces) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (finishing_ || broken_) return false;
    if (!pending_.empty() && replaces(pending_.back())) {
      pending_.back() = std::move(message);
    } else {
      pending_.push_back(std::move(message));
    }
    WriteNextLocked();
    return true;
  }
  bool Push(Message message) {
    return Push(std::move(message), [](const Message&) { return false; });
  }

  /// Ends the stream with `status` after the queued messages and, when given and no write failed,
  /// `last`. Only the first call counts.
  void End(const grpc::Status& status, Message* last = nullptr) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    if (finishing_) return;
    if (last != nullptr && !broken_) pending_.push_back(std::move(*last));
    finishing_ = true;
    final_status_ = status;
    WriteNextLocked();
  }

  /// For the reactor's OnWriteDone: a failed write drops the queue (the stream is broken).
  void OnWriteDone(bool ok) {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    writing_ = false;
    if (!ok) {
      broken_ = true;
      pending_.clear();
    }
    WriteNextLocked();
  }

  bool finishing() {
    std::lock_guard<std::recursive_mutex> lock(mutex_);
    return finishing_;
  }

 private:
  void WriteNextLocked() {
    if (writing_ || finished_) return;
    if (!pending_.empty()) {
      current_ = std::move(pending_.front());
      pending_.pop_front();
      writing_ = true;
      reactor_->StartWrite(&current_);
      return;
    }
    if (finishing_) {
      finished_ = true;
      reactor_->Finish(final_status_);
    }
  }

  Reactor* reactor_;
  std::recursive_mutex mutex_;
  std::deque<Message> pending_;
  Message current_;
  bool writing_ = false, broken_ = false, finishing_ = false, finished_ = false;
  grpc::Status final_status_;
};

}  // namespace synergos::server
