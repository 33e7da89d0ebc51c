// Admission to the one compute pool (DESIGN §2): at most `workers` jobs run and `queue`
// more wait; a job beyond that is refused at once (Overloaded → 503 + Retry-After)
// instead of piling up. HTTP threads call run() and block until their job is done;
// jobs never wait for other jobs (a plan's parallel_for helpers are the pool's own
// business and safe to queue behind, core/thread_pool.h).
//
// A job that waited past its request's deadline is not started (DeadlineExceeded).
// Thread-safe.
#pragma once

#include <atomic>
#include <condition_variable>
#include <exception>
#include <memory>
#include <mutex>
#include <optional>
#include <type_traits>
#include <utility>

#include "core/common/deadline.h"
#include "core/common/thread_pool.h"

namespace quadgrasp::server {

class ComputeQueue {
 public:
  ComputeQueue(int workers, size_t queue_capacity);
  ComputeQueue(const ComputeQueue&) = delete;  // its counters admit jobs to its one pool
  ComputeQueue& operator=(const ComputeQueue&) = delete;

  // Runs job() on the pool and returns its result; rethrows its exception. Throws
  // Overloaded without running it when the queue is full.
  template <class F>
  auto run(F&& job, const Deadline& deadline) -> std::invoke_result_t<F&> {
    using R = std::invoke_result_t<F&>;
    using Slot = std::conditional_t<std::is_void_v<R>, bool, std::optional<R>>;
    // The result handed over under a mutex rather than through a std::promise: the pool
    // thread keeps nothing of an exception once the caller may wake, so the caller is the
    // only thread that reads and frees it (a promise's shared state, which the pool thread
    // still holds after set_exception(), frees it on either thread, by a reference count
    // inside libstdc++ that ThreadSanitizer cannot see and reports as a race).
    struct Outcome {
      std::mutex mutex;
      std::condition_variable ready;
      bool done = false;
      Slot result{};
      std::exception_ptr error;
    };
    auto outcome = std::make_shared<Outcome>();  // the pool thread may still notify
    admit();
    pool_.submit([this, &job, deadline, outcome] {
      started();
      Slot result{};
      std::exception_ptr error;
      try {
        deadline.check();
        if constexpr (std::is_void_v<R>)
          job();
        else
          result.emplace(job());
      } catch (...) {
        error = std::current_exception();
      }
      finished();  // before the caller wakes: its next request must find the slot free
      {
        std::lock_guard lock(outcome->mutex);
        outcome->result = std::move(result);
        outcome->error = std::move(error);
        outcome->done = true;
      }
      outcome->ready.notify_one();
    });
    std::unique_lock lock(outcome->mutex);
    outcome->ready.wait(lock, [&] { return outcome->done; });
    if (outcome->error) std::rethrow_exception(std::exchange(outcome->error, nullptr));
    if constexpr (!std::is_void_v<R>) return std::move(*outcome->result);
  }

  ThreadPool& pool() { return pool_; }
  int workers() const { return pool_.size(); }
  size_t capacity() const { return capacity_; }
  size_t waiting() const { return waiting_.load(); }  // admitted, not started
  size_t running() const { return running_.load(); }
  bool full() const { return admitted_.load() >= size_t(pool_.size()) + capacity_; }

 private:
  void admit();  // throws Overloaded
  void started();
  void finished();

  ThreadPool pool_;
  size_t capacity_;
  std::atomic<size_t> admitted_{0}, waiting_{0}, running_{0};
};

}  // namespace quadgrasp::server
