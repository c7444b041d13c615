#include "core/planning/thread_pool.h"

#include <exception>
#include <memory>

namespace synergos::planning {
namespace {

thread_local const ThreadPool* current_pool = nullptr;

}  // namespace

ThreadPool::ThreadPool(std::size_t num_threads) {
  if (num_threads == 0) num_threads = std::thread::hardware_concurrency();
  if (num_threads == 0) num_threads = 1;
  workers_.reserve(num_threads);
  for (std::size_t i = 0; i < num_threads; ++i) workers_.emplace_back([this] { WorkerLoop(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& w : workers_) w.join();
}

bool ThreadPool::IsWorkerThread() const {
  return current_pool == this;
}

void ThreadPool::WorkerLoop() {
  current_pool = this;
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !queue_.empty(); });
      if (queue_.empty()) return;  // stopping and drained
      job = std::move(queue_.front());
      queue_.pop_front();
    }
    job();
  }
}

void ThreadPool::RunJob(std::size_t n, const std::function<void(std::size_t)>& task) {
  if (n == 0) return;
  std::vector<std::exception_ptr> errors(n);
  if (IsWorkerThread()) {
    for (std::size_t i = 0; i < n; ++i) {
      try {
        task(i);
      } catch (...) {
        errors[i] = std::current_exception();
      }
    }
  } else {
    // The job's bookkeeping lives on this stack frame: RunJob does not return before `remaining`
    // reaches 0, i.e. before the last task stopped touching it.
    std::mutex done_mutex;
    std::condition_variable done;
    std::size_t remaining = n;
    {
      std::lock_guard<std::mutex> lock(mutex_);
      for (std::size_t i = 0; i < n; ++i) {
        queue_.emplace_back([&, i] {
          try {
            task(i);
          } catch (...) {
            errors[i] = std::current_exception();
          }
          std::lock_guard<std::mutex> l(done_mutex);
          if (--remaining == 0) done.notify_all();
        });
      }
    }
    wake_.notify_all();
    std::unique_lock<std::mutex> lock(done_mutex);
    done.wait(lock, [&] { return remaining == 0; });
  }
  for (auto& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace synergos::planning
