// Admission to the compute pool (server/compute_queue.h): W running and Q waiting, the
// next job is refused at once (Overloaded); a job whose deadline passed while it waited
// is not started (DeadlineExceeded); values and exceptions come back to the caller.
// Running jobs are held at latches; the queue's own counters say when callers are in.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <latch>
#include <stdexcept>
#include <thread>
#include <vector>

#include "core/common/deadline.h"
#include "server/service/compute_queue.h"
#include "server/service/problem.h"
#include "tests/support/wait_until.h"

namespace quadgrasp::server {
namespace {

using testing::wait_until;

TEST(ComputeQueue, WithWorkersBusyAndTheQueueFullTheNextJobIsRefusedWithoutRunning) {
  constexpr int kWorkers = 2;
  constexpr size_t kQueue = 3;
  ComputeQueue queue(kWorkers, kQueue);
  ASSERT_EQ(queue.workers(), kWorkers);
  ASSERT_EQ(queue.capacity(), kQueue);

  std::latch running(kWorkers), release(1);
  std::vector<std::future<int>> calls;
  for (int i = 0; i < kWorkers; ++i)
    calls.push_back(std::async(std::launch::async, [&, i] {
      return queue.run(
          [&, i] {
            running.count_down();
            release.wait();
            return 100 + i;
          },
          Deadline{});
    }));
  running.wait();  // both workers are inside a job
  for (size_t i = 0; i < kQueue; ++i)
    calls.push_back(std::async(std::launch::async, [&, i] {
      return queue.run([i] { return 200 + int(i); }, Deadline{});
    }));
  wait_until([&] { return queue.waiting() == kQueue; });
  EXPECT_EQ(queue.running(), size_t(kWorkers));
  EXPECT_TRUE(queue.full());

  bool ran = false;
  try {
    queue.run([&] { return ran = true; }, Deadline{});
    ADD_FAILURE() << "a job beyond workers + queue was admitted";
  } catch (const Overloaded& e) {
    EXPECT_GE(e.retry_after_seconds(), 1);
  }
  EXPECT_FALSE(ran);
  EXPECT_EQ(queue.waiting(), kQueue) << "the refused job took a place";
  EXPECT_EQ(queue.running(), size_t(kWorkers));

  release.count_down();
  std::vector<int> results;
  for (auto& c : calls) results.push_back(c.get());
  EXPECT_EQ(results, (std::vector<int>{100, 101, 200, 201, 202}));
  EXPECT_EQ(queue.waiting(), 0u);
  EXPECT_EQ(queue.running(), 0u);
  EXPECT_FALSE(queue.full());
  EXPECT_EQ(queue.run([] { return 7; }, Deadline{}), 7) << "the slots were not given back";
}

TEST(ComputeQueue, AJobWhoseDeadlinePassedWhileQueuedIsNotStarted) {
  ComputeQueue queue(1, 4);
  std::latch running(1), release(1);
  auto blocker = std::async(std::launch::async, [&] {
    queue.run(
        [&] {
          running.count_down();
          release.wait();
        },
        Deadline{});
  });
  running.wait();
  // Admitted behind the blocker with a deadline that passes while it waits.
  const Deadline deadline(Deadline::Clock::now() + std::chrono::milliseconds(1));
  std::atomic<bool> started{false};
  auto late = std::async(std::launch::async,
                         [&] { return queue.run([&] { return started = true; }, deadline); });
  wait_until([&] { return queue.waiting() == 1; });
  wait_until([&] { return deadline.expired(); });
  release.count_down();
  blocker.get();
  EXPECT_THROW(late.get(), DeadlineExceeded);
  EXPECT_FALSE(started.load()) << "an expired job was started";
  EXPECT_EQ(queue.running(), 0u);
  EXPECT_EQ(queue.waiting(), 0u);
  // Already expired when submitted: refused the same way, and the slot comes back.
  EXPECT_THROW(queue.run([&] { return started = true; }, Deadline(Deadline::Clock::now())),
               DeadlineExceeded);
  EXPECT_FALSE(started.load());
  EXPECT_FALSE(queue.full());
}

TEST(ComputeQueue, ResultsAndExceptionsPropagateToTheCaller) {
  ComputeQueue queue(2, 2);
  EXPECT_EQ(queue.run([] { return std::string("plan"); }, Deadline{}), "plan");
  int side_effect = 0;
  queue.run([&] { side_effect = 3; }, Deadline{});  // void jobs
  EXPECT_EQ(side_effect, 3);
  try {
    queue.run([]() -> int { throw std::invalid_argument("levels must be positive"); }, Deadline{});
    ADD_FAILURE() << "the job's exception was lost";
  } catch (const std::invalid_argument& e) {
    EXPECT_STREQ(e.what(), "levels must be positive");
  }
  EXPECT_THROW(queue.run([] { throw std::runtime_error("void job failed"); }, Deadline{}),
               std::runtime_error);
  // A failing job gives its slot back like any other.
  EXPECT_EQ(queue.running(), 0u);
  EXPECT_EQ(queue.waiting(), 0u);
  EXPECT_EQ(queue.run([] { return 1; }, Deadline{}), 1);
}

TEST(ComputeQueue, JobsRunOnThePoolNotOnTheCallersThread) {
  ComputeQueue queue(1, 0);
  const auto caller = std::this_thread::get_id();
  EXPECT_NE(queue.run([] { return std::this_thread::get_id(); }, Deadline{}), caller);
}

}  // namespace
}  // namespace quadgrasp::server
