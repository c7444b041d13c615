#pragma once
// One stop signal for a planning job (docs/planning.md, "Cancellation"): an atomic flag, an optional
// deadline on std::chrono::steady_clock and an optional parent. Every task of a job polls the same
// token (or a child of it), so a cancelled call, an expired deadline or a won race reaches every
// running planner instance at its next poll.

#include <atomic>
#include <chrono>
#include <cstdint>

namespace synergos::planning {

class CancellationToken {
 public:
  using Clock = std::chrono::steady_clock;

  /// A token without deadline and without parent: it stops only when cancelled.
  CancellationToken() = default;
  /// A token that also stops when `parent` stops. `parent` may be nullptr.
  /// @pre `parent` outlives this token.
  explicit CancellationToken(const CancellationToken* parent) : parent_(parent) {}
  CancellationToken(const CancellationToken&) = delete;
  CancellationToken& operator=(const CancellationToken&) = delete;

  /// Sets the deadline (replacing an earlier one). Call before the token is shared between threads.
  void SetDeadline(Clock::time_point deadline) {
    deadline_ = deadline;
    has_deadline_ = true;
  }
  /// Deadline `seconds` from now; a non-finite or huge value means no deadline.
  void SetTimeout(double seconds);
  bool has_deadline() const { return has_deadline_; }
  Clock::time_point deadline() const { return deadline_; }

  /// Requests a stop. Safe from any thread, idempotent (the first call's time is kept).
  void Cancel() {
    std::int64_t expected = kNever;
    cancel_time_ns_.compare_exchange_strong(expected, Clock::now().time_since_epoch().count(),
                                            std::memory_order_acq_rel);
    cancelled_.store(true, std::memory_order_release);
  }

  /// True after Cancel() on this token or on an ancestor.
  bool IsCancelled() const {
    for (const CancellationToken* t = this; t != nullptr; t = t->parent_) {
      if (t->cancelled_.load(std::memory_order_acquire)) return true;
    }
    return false;
  }
  /// True when the deadline of this token or of an ancestor has passed.
  bool IsExpired() const {
    const CancellationToken* t = this;
    bool any_deadline = false;
    for (; t != nullptr; t = t->parent_) any_deadline = any_deadline || t->has_deadline_;
    if (!any_deadline) return false;
    const Clock::time_point now = Clock::now();
    for (t = this; t != nullptr; t = t->parent_) {
      if (t->has_deadline_ && now >= t->deadline_) return true;
    }
    return false;
  }
  /// IsCancelled() || IsExpired(): what a planner polls once per iteration.
  bool ShouldStop() const { return IsCancelled() || IsExpired(); }

  /// When this token started saying stop: the earliest of the Cancel() times and passed deadlines
  /// along the chain; Clock::time_point::max() while it does not. For measuring stop latency.
  Clock::time_point StopTime() const {
    Clock::time_point best = Clock::time_point::max();
    const Clock::time_point now = Clock::now();
    for (const CancellationToken* t = this; t != nullptr; t = t->parent_) {
      const std::int64_t c = t->cancel_time_ns_.load(std::memory_order_acquire);
      if (c != kNever) {
        const Clock::time_point tc{Clock::duration(c)};
        if (tc < best) best = tc;
      }
      if (t->has_deadline_ && t->deadline_ <= now && t->deadline_ < best) best = t->deadline_;
    }
    return best;
  }

 private:
  static constexpr std::int64_t kNever = INT64_MIN;

  std::atomic<bool> cancelled_{false};
  std::atomic<std::int64_t> cancel_time_ns_{kNever};
  bool has_deadline_ = false;
  Clock::time_point deadline_{};
  const CancellationToken* parent_ = nullptr;
};

inline void CancellationToken::SetTimeout(double seconds) {
  // NOTE: 1e6 s (11 days) caps the duration so that now + seconds cannot overflow the clock.
  if (!(seconds < 1e6)) {
    has_deadline_ = false;
    return;
  }
  const auto d =
      std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds < 0 ? 0.0 : seconds));
  SetDeadline(Clock::now() + d);
}

}  // namespace synergos::planning
