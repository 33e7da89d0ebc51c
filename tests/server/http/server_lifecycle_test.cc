// `quadgrasp serve` under more work than it takes, and when it is told to stop: a full
// compute queue answers 503 with Retry-After (never anything else), a request past its
// deadline 504, SIGTERM lets the request in flight finish before the process exits 0,
// and the import workers it started ahead are replaced as they are used and do not
// outlive it.
#include <signal.h>

#include <filesystem>
#include <fstream>
#include <future>
#include <map>
#include <thread>

#include <gtest/gtest.h>

#include "core/shapes/mesh_generators.h"
#include "tests/support/server_process.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

using api::Json;
using testing::ServerProcess;
using Clock = std::chrono::steady_clock;

// Ten different meshes (a bottle moved by i mm): ten cold requests.
std::string moved_bottle(int i, double resolution = 1.0) {
  return to_binary_stl(transformed(make_pet_bottle(resolution),
                                   Eigen::Isometry3d(Eigen::Translation3d(0.001 * i, 0, 0))));
}

// Whether process `pid` is gone, not even a zombie, within a few seconds. (Once the
// server is gone its leftovers are init's: a killed worker it did not reap may be reaped
// there, so ImportWorkerPool.DestroyingItKillsAndReapsEveryIdleWorker checks the reaping
// itself; this checks that no worker outlives the server.)
bool eventually_gone(pid_t pid) {
  const auto until = Clock::now() + std::chrono::seconds(5);
  while (Clock::now() < until) {
    if (!std::filesystem::exists("/proc/" + std::to_string(pid))) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(ServerQueue, AFullQueueAnswers503WithRetryAfterAndNothingElse) {
  ServerProcess server({"--workers", "1", "--queue", "1"});
  std::vector<std::string> bodies;
  for (int i = 0; i < 10; ++i) bodies.push_back(moved_bottle(i));
  std::vector<std::future<std::pair<int, std::string>>> answers;
  for (int i = 0; i < 10; ++i)
    answers.push_back(std::async(std::launch::async, [&, i] {
      auto c = server.client();
      auto r = c->Post("/v1/plan", bodies[i], "model/stl");
      if (!r) return std::make_pair(-1, std::string());
      return std::make_pair(r->status, r->get_header_value("Retry-After") + "|" +
                                           r->get_header_value("Content-Type"));
    }));
  int ok = 0, overloaded = 0;
  for (auto& f : answers) {
    const auto [status, headers] = f.get();
    ASSERT_TRUE(status == 200 || status == 503) << status << " " << headers;
    if (status == 200) ++ok;
    if (status == 503) {
      ++overloaded;
      EXPECT_EQ(headers, "1|application/problem+json");
    }
  }
  EXPECT_GE(ok, 1);
  EXPECT_GE(overloaded, 1);
  std::printf("--workers 1 --queue 1, 10 cold requests: %d answered, %d refused with 503\n", ok,
              overloaded);
  auto health = server.client()->Get("/healthz");
  ASSERT_TRUE(health);
  EXPECT_EQ(health->status, 200);
}

TEST(ServerQueue, ARequestPastItsDeadlineIs504) {
  ServerProcess server({"--timeout", "0.2"});
  auto r = server.client()->Post("/v1/segment", to_binary_stl(make_pet_bottle(3.0)), "model/stl");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 504) << r->body;
  EXPECT_EQ(r->get_header_value("Content-Type"), "application/problem+json");
  EXPECT_EQ(server.client()->Get("/healthz")->status, 200);
}

TEST(ServerLifecycle, SigtermLetsTheRequestInFlightFinishThenExitsZero) {
  ServerProcess server;
  const std::string big = moved_bottle(0, 3.0);  // a segmentation of about a second
  auto in_flight = std::async(std::launch::async, [&] {
    auto c = server.client();
    auto r = c->Post("/v1/plan", big, "model/stl");
    return r ? std::make_pair(r->status, Json::parse(r->body, nullptr, false))
             : std::make_pair(-1, Json());
  });
  // Wait until its job runs (its body is in and the pool has it).
  const auto until = Clock::now() + std::chrono::seconds(20);
  for (;;) {
    const auto metrics = server.client()->Get("/metrics");
    ASSERT_TRUE(metrics);
    if (testing::metric(metrics->body, "quadgrasp_jobs_running") >= 1) break;
    ASSERT_LT(Clock::now(), until) << "the request never started";
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  server.signal(SIGTERM);
  const auto [status, answer] = in_flight.get();
  EXPECT_EQ(status, 200) << answer.dump().substr(0, 300);
  EXPECT_GE(answer.value("grasps", Json::array()).size(), 1u);
  const auto exit_status = server.wait_exit(20);
  ASSERT_TRUE(exit_status.has_value());
  EXPECT_EQ(*exit_status, 0);
  // New connections are refused once it stopped listening.
  auto late = server.client(2)->Get("/healthz");
  EXPECT_FALSE(late);
  bool drained = false, exited = false;
  for (const auto& line : server.log()) {
    drained |= line.value("event", "") == "draining" && line.value("signal", "") == "SIGTERM";
    exited |= line.value("event", "") == "exit" && line.value("status", -1) == 0;
  }
  EXPECT_TRUE(drained);
  EXPECT_TRUE(exited);
}

TEST(ServerLifecycle, SigintOnAnIdleServerExitsZeroAtOnce) {
  ServerProcess server;
  auto c = server.client();
  c->set_keep_alive(true);
  ASSERT_EQ(c->Get("/healthz")->status, 200);  // an idle keep-alive connection stays open
  const auto t = Clock::now();
  server.signal(SIGINT);
  const auto exit_status = server.wait_exit(10);
  ASSERT_TRUE(exit_status.has_value());
  EXPECT_EQ(*exit_status, 0);
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - t).count(), 2.0);
}

// The children of process `pid` (every thread's list), with their executables' names.
std::map<pid_t, std::string> children_of(pid_t pid) {
  std::map<pid_t, std::string> out;
  const std::string proc = "/proc/" + std::to_string(pid);
  std::error_code ec;
  for (const auto& task : std::filesystem::directory_iterator(proc + "/task", ec)) {
    std::ifstream in(task.path() / "children");
    for (pid_t child; in >> child;)
      out[child] = std::filesystem::read_symlink("/proc/" + std::to_string(child) + "/exe", ec)
                       .filename()
                       .string();
  }
  return out;
}

bool idle_import_workers_are(const ServerProcess& server, double n) {
  const auto until = Clock::now() + std::chrono::seconds(20);
  while (Clock::now() < until) {
    const auto r = server.client()->Get("/metrics");
    if (r && testing::metric(r->body, "quadgrasp_import_workers_idle") == n) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  return false;
}

TEST(ServerLifecycle, ImportWorkersStartedAheadAreReplacedAndDieWithTheServer) {
  ServerProcess server({"--import-pool", "2"});
  ASSERT_TRUE(idle_import_workers_are(server, 2));
  const auto before = children_of(server.pid());
  ASSERT_EQ(before.size(), 2u);
  for (const auto& [pid, exe] : before) EXPECT_EQ(exe, "quadgrasp-import");

  auto r = server.client()->Post("/v1/segment", moved_bottle(0, 3.0), "model/stl");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body.substr(0, 300);
  ASSERT_TRUE(idle_import_workers_are(server, 2));
  const auto after = children_of(server.pid());
  EXPECT_EQ(after.size(), 2u);  // the one that served exited and was reaped
  size_t kept = 0;
  for (const auto& [pid, exe] : after) kept += before.count(pid);
  EXPECT_EQ(kept, 1u);

  server.signal(SIGTERM);
  const auto exit_status = server.wait_exit(20);
  ASSERT_TRUE(exit_status.has_value());
  EXPECT_EQ(*exit_status, 0);
  for (const auto& [pid, exe] : after) {
    const bool gone = eventually_gone(pid);
    EXPECT_TRUE(gone) << "import worker " << pid << " outlived the server";
  }
}

TEST(ServerLifecycle, ImportPoolZeroStartsNoWorkerAhead) {
  ServerProcess server({"--import-pool", "0"});
  auto r = server.client()->Post("/v1/segment", moved_bottle(1, 3.0), "model/stl");
  ASSERT_TRUE(r);
  EXPECT_EQ(r->status, 200) << r->body.substr(0, 300);
  EXPECT_TRUE(children_of(server.pid()).empty());
  const auto metrics = server.client()->Get("/metrics");
  ASSERT_TRUE(metrics);
  EXPECT_EQ(testing::metric(metrics->body, "quadgrasp_import_workers_idle"), 0);
}

TEST(ServerLifecycle, BadFlagsAndABusyPortFailToStart) {
  ServerProcess first;
  // `timeout`: a server that did bind would otherwise serve forever.
  const std::string command =
      "timeout 10 " + testing::bin_dir() +
      "/quadgrasp serve --listen 127.0.0.1:" + std::to_string(first.port()) + " 2>&1";
  FILE* p = ::popen(command.c_str(), "r");
  char buf[4096];
  std::string out;
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = ::pclose(p);
  EXPECT_NE(WEXITSTATUS(status), 0) << out;
  EXPECT_NE(out.find("cannot listen"), std::string::npos) << out;
  for (const char* bad :
       {"--workers 0", "--listen nowhere", "--timeout -1", "--max-body-bytes 12"}) {
    const std::string c = "timeout 10 " + testing::bin_dir() + "/quadgrasp serve " + bad + " 2>&1";
    FILE* q = ::popen(c.c_str(), "r");
    std::string o;
    for (size_t n; (n = std::fread(buf, 1, sizeof buf, q)) > 0;) o.append(buf, n);
    EXPECT_EQ(WEXITSTATUS(::pclose(q)), 2) << bad << ": " << o;
  }
}

}  // namespace
}  // namespace quadgrasp
