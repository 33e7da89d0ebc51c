#include "core/common/thread_pool.h"

#include <atomic>
#include <exception>
#include <memory>
#include <utility>

namespace quadgrasp {

ThreadPool::ThreadPool(int threads) {
  for (int i = 0; i < std::max(1, threads); ++i) threads_.emplace_back([this] { run(); });
}

ThreadPool::~ThreadPool() {
  {
    std::lock_guard lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_) t.join();
}

size_t ThreadPool::queued() const {
  std::lock_guard lock(mutex_);
  return jobs_.size();
}

void ThreadPool::submit(std::function<void()> job) {
  {
    std::lock_guard lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  wake_.notify_one();
}

void ThreadPool::run() {
  for (;;) {
    std::function<void()> job;
    {
      std::unique_lock lock(mutex_);
      wake_.wait(lock, [this] { return stopping_ || !jobs_.empty(); });
      if (jobs_.empty()) return;  // stopping, and nothing left to do
      job = std::move(jobs_.front());
      jobs_.pop_front();
    }
    job();
  }
}

namespace {

// Shared by the caller and its helpers; helpers that start after the caller returned
// find no step left and touch nothing but this state.
struct ForState {
  size_t n = 0;
  std::atomic<size_t> next{0};
  std::atomic<int> active{0};
  std::atomic<bool> failed{false};
  std::mutex mutex;
  std::condition_variable done;
  std::exception_ptr error;
  const std::function<void(size_t)>* step = nullptr;

  void work() {
    for (size_t i; !failed.load() && (i = next.fetch_add(1)) < n;) {
      try {
        (*step)(i);
      } catch (...) {
        std::lock_guard lock(mutex);
        if (!error) error = std::current_exception();
        failed = true;
      }
    }
  }
};

}  // namespace

void ThreadPool::parallel_for(size_t n, const std::function<void(size_t)>& step) {
  if (n == 0) return;
  auto state = std::make_shared<ForState>();
  state->n = n;
  state->step = &step;
  const size_t helpers = std::min(n - 1, threads_.size());
  for (size_t h = 0; h < helpers; ++h)
    submit([state] {
      state->active.fetch_add(1);
      state->work();
      if (state->active.fetch_sub(1) == 1) {
        std::lock_guard lock(state->mutex);
        state->done.notify_all();
      }
    });
  state->work();
  // Every step is taken; wait for the helpers still running one.
  std::unique_lock lock(state->mutex);
  state->done.wait(lock, [&] { return state->active.load() == 0; });
  // Taken out of the state, which a helper's job may be the last to release: the
  // exception is then this thread's alone (ThreadSanitizer cannot see the exception's
  // own reference count, kept by the uninstrumented C++ runtime).
  if (std::exception_ptr error = std::exchange(state->error, nullptr)) {
    lock.unlock();
    std::rethrow_exception(error);
  }
}

void parallel_for(ThreadPool* pool, size_t n, const std::function<void(size_t)>& step) {
  if (pool) return pool->parallel_for(n, step);
  for (size_t i = 0; i < n; ++i) step(i);
}

}  // namespace quadgrasp
