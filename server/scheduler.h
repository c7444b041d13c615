#pragma once
// The server's bounded scheduler (docs/server.md, "Scheduler"): a fixed set of worker threads and
// one FIFO queue with a limit. Every RPC's work runs here, never on gRPC's callback threads; a call
// that finds the queue full is answered RESOURCE_EXHAUSTED at once instead of waiting.
//
// NOTE: core/planning's ThreadPool runs the tasks of one job and blocks its caller until they are
// done (RunJob), without a queue limit: it is the pool a Plan call will race its instances on, not
// an admission queue. This scheduler admits calls; the planning pool runs inside one of them.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace synergos::server {

class Scheduler {
 public:
  /// `num_threads` workers (0: std::thread::hardware_concurrency(), at least 1); at most
  /// `queue_limit` jobs wait (>= 1) besides the running ones.
  Scheduler(std::size_t num_threads, std::size_t queue_limit);
  /// Shutdown().
  ~Scheduler();
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;

  /// Queues `job`; false (and `job` not taken) when the queue holds queue_limit jobs or the
  /// scheduler is shutting down.
  bool TrySubmit(std::function<void()> job);

  /// Stops taking jobs, runs the queued ones, joins the workers. Idempotent.
  void Shutdown();

  std::size_t num_threads() const { return workers_.size(); }
  std::size_t queue_limit() const { return queue_limit_; }
  std::size_t queued() const;
  std::size_t running() const;

 private:
  void WorkerLoop();

  std::size_t queue_limit_;
  std::vector<std::thread> workers_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  std::size_t running_ = 0;
  bool stopping_ = false;
};

}  // namespace synergos::server
