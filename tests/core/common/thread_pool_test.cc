// The compute pool (core/thread_pool.h): every step runs once, nesting does not
// deadlock, exceptions come back to the caller, the destructor drains the queue.
// Synchronisation by latches only; a deadlock shows as the test's timeout.
#include <gtest/gtest.h>

#include <atomic>
#include <latch>
#include <memory>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/common/thread_pool.h"

namespace quadgrasp {
namespace {

class ThreadPoolWith : public ::testing::TestWithParam<int> {};
INSTANTIATE_TEST_SUITE_P(Threads, ThreadPoolWith, ::testing::Values(1, 2, 4));

TEST_P(ThreadPoolWith, ParallelForVisitsEveryIndexExactlyOnce) {
  ThreadPool pool(GetParam());
  for (size_t n : {size_t{0}, size_t{1}, size_t{2}, size_t{10007}}) {
    std::vector<std::atomic<int>> visits(n);
    pool.parallel_for(n, [&](size_t i) { visits[i].fetch_add(1); });
    for (size_t i = 0; i < n; ++i) ASSERT_EQ(visits[i].load(), 1) << "index " << i << " of " << n;
  }
}

TEST_P(ThreadPoolWith, NestedParallelForInsideAPoolJobDoesNotDeadlock) {
  // Every pool thread is busy with an outer step that itself spreads inner steps
  // over the pool: helpers queued behind the outer job must not be waited for.
  ThreadPool pool(GetParam());
  constexpr size_t kOuter = 16, kInner = 50;
  std::vector<std::atomic<int>> visits(kOuter * kInner);
  const int jobs_seen = run_in_pool(pool, [&] {
    pool.parallel_for(kOuter, [&](size_t i) {
      pool.parallel_for(kInner, [&](size_t j) { visits[i * kInner + j].fetch_add(1); });
    });
    return 1;
  });
  EXPECT_EQ(jobs_seen, 1);
  for (size_t k = 0; k < visits.size(); ++k) ASSERT_EQ(visits[k].load(), 1) << "step " << k;
}

TEST_P(ThreadPoolWith, AStepsExceptionIsRethrownAndThePoolStaysUsable) {
  ThreadPool pool(GetParam());
  std::atomic<int> ran{0};
  try {
    pool.parallel_for(1000, [&](size_t i) {
      ran.fetch_add(1);
      if (i == 37) throw std::runtime_error("step 37 failed");
    });
    ADD_FAILURE() << "parallel_for swallowed the step's exception";
  } catch (const std::runtime_error& e) {
    EXPECT_STREQ(e.what(), "step 37 failed");
  }
  EXPECT_GE(ran.load(), 1);
  EXPECT_LE(ran.load(), 1000);
  // The failed loop left no helper behind holding a thread: a full loop still visits all.
  std::vector<std::atomic<int>> visits(500);
  pool.parallel_for(visits.size(), [&](size_t i) { visits[i].fetch_add(1); });
  for (size_t i = 0; i < visits.size(); ++i) ASSERT_EQ(visits[i].load(), 1) << i;
  EXPECT_EQ(run_in_pool(pool, [] { return 7; }), 7);
}

TEST(ThreadPool, RunInPoolReturnsTheValueAndRethrowsTheException) {
  ThreadPool pool(2);
  const std::thread::id caller = std::this_thread::get_id();
  const std::thread::id ran_on = run_in_pool(pool, [] { return std::this_thread::get_id(); });
  EXPECT_NE(ran_on, caller) << "run_in_pool ran on the caller's thread, not the pool's";
  EXPECT_EQ(run_in_pool(pool, [] { return std::string("answer"); }), "answer");
  EXPECT_THROW(run_in_pool(pool, []() -> int { throw std::invalid_argument("bad"); }),
               std::invalid_argument);
  EXPECT_EQ(run_in_pool(pool, [] { return 42; }), 42);
}

TEST(ThreadPool, FreeParallelForWithoutAPoolIsAPlainLoopInOrder) {
  std::vector<size_t> order;
  parallel_for(nullptr, 5, [&](size_t i) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<size_t>{0, 1, 2, 3, 4}));
}

TEST(ThreadPool, DestructorFinishesTheQueuedJobs) {
  // One thread, held inside a job, so the others stay queued until the destructor runs.
  auto pool = std::make_unique<ThreadPool>(1);
  std::latch holding(1), release(1);
  pool->submit([&] {
    holding.count_down();
    release.wait();
  });
  holding.wait();
  constexpr int kQueued = 20;
  std::atomic<int> done{0};
  for (int i = 0; i < kQueued; ++i) pool->submit([&] { done.fetch_add(1); });
  EXPECT_EQ(pool->queued(), size_t(kQueued));
  EXPECT_EQ(done.load(), 0);
  std::latch destroying(1);
  std::thread destroyer([&] {
    destroying.count_down();
    pool.reset();
  });
  destroying.wait();
  release.count_down();
  destroyer.join();
  EXPECT_EQ(done.load(), kQueued);
}

}  // namespace
}  // namespace quadgrasp
