#include "core/execution/execution_state.h"

#include <algorithm>

namespace synergos::execution {

const char* StateName(ExecutionState state) {
  switch (state) {
    case ExecutionState::kQueued:
      return "QUEUED";
    case ExecutionState::kRunning:
      return "RUNNING";
    case ExecutionState::kSucceeded:
      return "SUCCEEDED";
    case ExecutionState::kAborted:
      return "ABORTED";
    case ExecutionState::kStopped:
      return "STOPPED";
  }
  return "UNKNOWN";
}

bool IsTerminal(ExecutionState state) {
  return state == ExecutionState::kSucceeded || state == ExecutionState::kAborted ||
         state == ExecutionState::kStopped;
}

bool ExecutionStateMachine::Start() {
  if (state_ != ExecutionState::kQueued) return false;
  state_ = ExecutionState::kRunning;
  return true;
}

bool ExecutionStateMachine::Succeed(double now) {
  if (state_ != ExecutionState::kRunning) return false;
  state_ = ExecutionState::kSucceeded;
  end_time_ = now;
  settle_time_ = now;
  return true;
}

bool ExecutionStateMachine::Abort(double now, const std::string& reason, double settle_time) {
  return End(ExecutionState::kAborted, now, reason, settle_time);
}

bool ExecutionStateMachine::Stop(double now, const std::string& reason, double settle_time) {
  return End(ExecutionState::kStopped, now, reason, settle_time);
}

bool ExecutionStateMachine::End(ExecutionState to, double now, const std::string& reason,
                                double settle_time) {
  if (terminal()) return false;
  state_ = to;
  reason_ = reason;
  end_time_ = now;
  settle_time_ = std::max(now, settle_time);
  return true;
}

}  // namespace synergos::execution
