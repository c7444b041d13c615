#pragma once
// A fixed-size thread pool shared by planning jobs (docs/planning.md, "Thread pool"). A job submits
// N tasks and waits for all of them; tasks beyond the number of workers wait in one FIFO queue, so
// concurrent jobs never run more threads than the pool has. Cancellation is cooperative: tasks poll
// a CancellationToken (cancel.h); a task still queued when its job is cancelled runs, sees the token
// and returns at once.

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace synergos::planning {

class ThreadPool {
 public:
  /// `num_threads` workers; 0 means std::thread::hardware_concurrency() (at least 1).
  explicit ThreadPool(std::size_t num_threads = 0);
  /// Finishes the queued tasks, then joins the workers.
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  std::size_t size() const { return workers_.size(); }

  /// Runs `task(0) ... task(n - 1)` on the pool and returns when all have returned. An exception
  /// thrown by a task is rethrown here (the first one, by task index) after every task finished.
  /// Called from one of this pool's own workers (a task starting a nested job), the tasks run
  /// inline on the calling thread, one after the other, instead of deadlocking the pool.
  void RunJob(std::size_t n, const std::function<void(std::size_t index)>& task);

  /// True when the calling thread is a worker of this pool.
  bool IsWorkerThread() const;

 private:
  void WorkerLoop();

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> queue_;
  bool stopping_ = false;
};

}  // namespace synergos::planning
