#pragma once
// The life of one execution (docs/execution.md, "States"): QUEUED until its start time, RUNNING
// until it succeeds or a fault or a stop ends it. SUCCEEDED, ABORTED and STOPPED are terminal; an
// execution that ended while its controllers moved is "settled" once the stop's end time has passed.
// Not thread-safe: the owner serialises the calls.

#include <string>

namespace synergos::execution {

enum class ExecutionState { kQueued, kRunning, kSucceeded, kAborted, kStopped };

/// "QUEUED", "RUNNING", "SUCCEEDED", "ABORTED", "STOPPED".
const char* StateName(ExecutionState state);
bool IsTerminal(ExecutionState state);

class ExecutionStateMachine {
 public:
  ExecutionState state() const { return state_; }
  const std::string& reason() const { return reason_; }
  /// Server clock at which the terminal state was reached; 0 before.
  double end_time() const { return end_time_; }
  /// Server clock at which every controller is at rest (the stop's end, or end_time()).
  double settle_time() const { return settle_time_; }
  bool terminal() const { return IsTerminal(state_); }
  bool Settled(double now) const { return terminal() && now >= settle_time_; }

  /// QUEUED -> RUNNING. Returns false (and changes nothing) in any other state.
  bool Start();
  /// RUNNING -> SUCCEEDED at `now`. Returns false in any other state.
  bool Succeed(double now);
  /// QUEUED or RUNNING -> ABORTED (a fault) or STOPPED (a stop request), with the reason and the
  /// time at which the controllers will be at rest (>= now). Returns false (and keeps the first
  /// reason) when already terminal: the first fault wins.
  bool Abort(double now, const std::string& reason, double settle_time);
  bool Stop(double now, const std::string& reason, double settle_time);

 private:
  bool End(ExecutionState to, double now, const std::string& reason, double settle_time);

  ExecutionState state_ = ExecutionState::kQueued;
  std::string reason_;
  double end_time_ = 0.0;
  double settle_time_ = 0.0;
};

}  // namespace synergos::execution
