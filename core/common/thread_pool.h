// A fixed pool of compute threads (DESIGN §2: segmentation, candidates, collision
// checks and scoring run here; HTTP threads only parse, wait and answer).
//
// submit() queues a job; parallel_for() spreads n independent steps over the pool and
// the calling thread. The caller always works on the steps itself and waits only for
// helpers that actually started, so parallel_for may be called from inside a pool job
// without deadlocking on helpers queued behind it. Thread-safe; the destructor
// finishes the queued jobs and joins.
#pragma once

#include <condition_variable>
#include <cstddef>
#include <deque>
#include <functional>
#include <future>
#include <mutex>
#include <thread>
#include <vector>

namespace quadgrasp {

class ThreadPool {
 public:
  explicit ThreadPool(int threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int size() const { return int(threads_.size()); }
  size_t queued() const;
  void submit(std::function<void()> job);

  // Calls step(i) for every i in [0, n), in any order and on any threads (the caller's
  // included). The first exception thrown by a step is rethrown here, after the other
  // started steps finished; the remaining steps are skipped.
  void parallel_for(size_t n, const std::function<void(size_t)>& step);

 private:
  void run();
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::deque<std::function<void()>> jobs_;
  bool stopping_ = false;
  std::vector<std::thread> threads_;
};

// parallel_for on a pool, or a plain loop without one.
void parallel_for(ThreadPool* pool, size_t n, const std::function<void(size_t)>& step);

// Runs fn as one job of the pool and waits for its result (or exception): the work,
// its parallel_for calls included, then uses exactly the pool's threads and not the
// caller's (the command line and the benchmarks; the server queues its own jobs).
template <class F>
auto run_in_pool(ThreadPool& pool, F&& fn) -> decltype(fn()) {
  auto task = std::make_shared<std::packaged_task<decltype(fn())()>>(std::forward<F>(fn));
  auto result = task->get_future();
  pool.submit([task] { (*task)(); });
  return result.get();
}

}  // namespace quadgrasp
