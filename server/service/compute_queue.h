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
#include <future>
#include <memory>
#include <type_traits>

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
    // Shared with the pool thread, which may still be inside set_value() when get()
    // returns here.
    auto promise = std::make_shared<std::promise<R>>();
    std::future<R> done = promise->get_future();
    admit();
    pool_.submit([this, &job, deadline, promise] {
      started();
      try {
        deadline.check();
        if constexpr (std::is_void_v<R>) {
          job();
          finished();
          promise->set_value();
        } else {
          R result = job();
          finished();  // before the caller wakes: its next request must find the slot free
          promise->set_value(std::move(result));
        }
      } catch (...) {
        finished();
        promise->set_exception(std::current_exception());
      }
    });
    return done.get();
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
