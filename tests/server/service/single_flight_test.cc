// Single flight (server/single_flight.h): concurrent callers for one key share one
// make(), its value or its exception; nothing failed is remembered; keys are
// independent. The leader's make() is held at a latch until every other caller has
// joined (SingleFlight::waiting), so "concurrent" is certain, not a matter of timing.
#include <gtest/gtest.h>

#include <atomic>
#include <future>
#include <latch>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "server/service/single_flight.h"
#include "tests/support/wait_until.h"

namespace quadgrasp::server {
namespace {

using Flight = SingleFlight<std::string>;

using testing::wait_until;

TEST(SingleFlight, ConcurrentCallersForOneKeyMakeItOnceAndShareThePointer) {
  Flight flight;
  constexpr int kCallers = 8;
  std::atomic<int> made{0};
  std::latch leader_inside(1), release(1);
  auto make = [&] {
    made.fetch_add(1);
    leader_inside.count_down();
    release.wait();
    return std::make_shared<const std::string>("segmentation");
  };
  std::vector<std::future<std::pair<Flight::Ptr, bool>>> calls;
  auto call = [&] {
    bool leader = false;
    Flight::Ptr p = flight.run("mesh", make, &leader);
    return std::make_pair(p, leader);
  };
  calls.push_back(std::async(std::launch::async, call));
  leader_inside.wait();  // the first call leads and is inside make()
  for (int i = 1; i < kCallers; ++i) calls.push_back(std::async(std::launch::async, call));
  wait_until([&] { return flight.waiting("mesh") == size_t(kCallers - 1); });
  EXPECT_EQ(flight.in_flight(), 1u);
  release.count_down();

  std::vector<Flight::Ptr> results;
  int leaders = 0;
  for (auto& c : calls) {
    auto [p, leader] = c.get();
    results.push_back(p);
    leaders += leader;
  }
  EXPECT_EQ(made.load(), 1);
  EXPECT_EQ(leaders, 1);
  ASSERT_NE(results[0], nullptr);
  EXPECT_EQ(*results[0], "segmentation");
  for (const auto& p : results) EXPECT_EQ(p.get(), results[0].get()) << "a caller got its own copy";
  EXPECT_EQ(flight.in_flight(), 0u);
  EXPECT_EQ(flight.waiting("mesh"), 0u);
}

TEST(SingleFlight, AnExceptionReachesEveryWaiterAndTheNextCallTriesAgain) {
  Flight flight;
  constexpr int kCallers = 5;
  std::atomic<int> made{0};
  std::latch leader_inside(1), release(1);
  auto failing = [&]() -> Flight::Ptr {
    made.fetch_add(1);
    leader_inside.count_down();
    release.wait();
    throw std::runtime_error("import worker died");
  };
  auto call = [&] { return flight.run("mesh", failing); };
  std::vector<std::future<Flight::Ptr>> calls;
  calls.push_back(std::async(std::launch::async, call));
  leader_inside.wait();
  for (int i = 1; i < kCallers; ++i) calls.push_back(std::async(std::launch::async, call));
  wait_until([&] { return flight.waiting("mesh") == size_t(kCallers - 1); });
  release.count_down();
  for (auto& c : calls) {
    try {
      c.get();
      ADD_FAILURE() << "a waiter got a value from a make() that threw";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "import worker died");
    }
  }
  EXPECT_EQ(made.load(), 1);
  EXPECT_EQ(flight.in_flight(), 0u);

  // The failure is not remembered: the next call leads and makes it.
  bool leader = false;
  const Flight::Ptr again = flight.run(
      "mesh", [] { return std::make_shared<const std::string>("second try"); }, &leader);
  EXPECT_TRUE(leader);
  ASSERT_NE(again, nullptr);
  EXPECT_EQ(*again, "second try");
}

TEST(SingleFlight, DifferentKeysRunIndependently) {
  // While key a's make() is held, a call for key b leads, makes and returns (a shared
  // lock across keys would hang here until the test's timeout).
  Flight flight;
  std::latch a_inside(1), release_a(1);
  auto a = std::async(std::launch::async, [&] {
    return flight.run("a", [&] {
      a_inside.count_down();
      release_a.wait();
      return std::make_shared<const std::string>("A");
    });
  });
  a_inside.wait();
  bool b_leader = false;
  const Flight::Ptr b = flight.run(
      "b", [] { return std::make_shared<const std::string>("B"); }, &b_leader);
  EXPECT_TRUE(b_leader);
  EXPECT_EQ(*b, "B");
  EXPECT_EQ(flight.in_flight(), 1u);  // a is still in flight
  EXPECT_EQ(flight.waiting("a"), 0u);
  release_a.count_down();
  EXPECT_EQ(*a.get(), "A");
  // Sequential calls are not deduplicated: each makes its own value.
  const Flight::Ptr b2 = flight.run("b", [] { return std::make_shared<const std::string>("B2"); });
  EXPECT_EQ(*b2, "B2");
}

}  // namespace
}  // namespace quadgrasp::server
