// The pool of import workers started ahead, with real quadgrasp-import processes: the
// same triangles as a worker of its own, one request per worker, refills, workers that
// died while idle, the limits and their errors, and nothing left behind.
#include <signal.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <set>
#include <thread>

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/common/sanitizers.h"
#include "core/import/import_worker_client.h"
#include "core/import/import_worker_pool.h"
#include "core/import/mesh_import.h"
#include "tests/support/child_processes.h"
#include "tests/support/missing_worker.h"
#include "tests/support/test_meshes.h"
#include "tests/support/tiny_mesh_files.h"

namespace quadgrasp {
namespace {

using Clock = std::chrono::steady_clock;

char process_state(pid_t pid) {  // 'S' sleeping, 'Z' zombie, ...; 0 if gone
  std::ifstream in("/proc/" + std::to_string(pid) + "/stat");
  std::string line;
  if (!std::getline(in, line)) return 0;
  const size_t paren = line.rfind(')');
  return paren + 2 < line.size() ? line[paren + 2] : 0;
}

template <class Pred>
bool eventually(Pred pred, double seconds = 10) {
  const auto until = Clock::now() + std::chrono::duration<double>(seconds);
  while (!pred()) {
    if (Clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

// A stand-in that says it is ready (the ReadyNotice of import_worker_protocol.h:
// "QRDY", version 2) and then never answers.
const char kReadyThenHang[] = "printf 'QRDY\\002\\000\\000\\000'; exec /bin/sleep infinity";

}  // namespace

TEST(ImportWorkerPool, APooledWorkerGivesTheSameTrianglesAsAWorkerOfItsOwn) {
  ImportOptions o;
  ImportWorkerPool pool(1, o);
  const std::string worker = find_import_worker("");
  const testing::TinyMesh sphere = testing::tiny_sphere(12, 16);
  const std::vector<std::pair<MeshFormat, std::string>> files = {
      {MeshFormat::stl, testing::binary_stl(sphere)},
      {MeshFormat::stl, testing::ascii_stl(sphere)},
      {MeshFormat::obj, testing::obj(sphere)},
      {MeshFormat::ply, testing::binary_ply(sphere)},
      {MeshFormat::off, testing::off(sphere)},
      {MeshFormat::glb, testing::glb(sphere)}};
  for (const auto& [format, bytes] : files) {
    ASSERT_TRUE(pool.wait_until_full(10));
    ImportStats own_stats, pooled_stats;
    const auto own = run_import_worker(bytes, format, o.limits, worker, nullptr, &own_stats);
    const auto pooled = run_import_worker(bytes, format, o.limits, worker, &pool, &pooled_stats);
    EXPECT_FALSE(own_stats.worker_pooled);
    EXPECT_TRUE(pooled_stats.worker_pooled) << to_string(format);
    ASSERT_EQ(own.size(), 3u * sphere.faces.size());
    ASSERT_EQ(pooled.size(), own.size());
    EXPECT_EQ(std::memcmp(pooled.data(), own.data(), own.size() * sizeof(Eigen::Vector3d)), 0)
        << to_string(format);
  }
}

TEST(ImportWorkerPool, EachWorkerServesOneImportAndThePoolRefills) {
  ImportOptions o;
  ImportWorkerPool pool(2, o);
  o.worker_pool = &pool;
  ASSERT_TRUE(pool.wait_until_full(10));
  std::set<pid_t> seen = testing::children();
  ASSERT_EQ(seen.size(), 2u);
  const std::string stl = testing::binary_stl(testing::tiny_box());
  for (int i = 0; i < 4; ++i) {
    const std::set<pid_t> before = testing::children();
    ImportStats st;
    EXPECT_EQ(import_mesh(stl, o, &st).mesh.faces.size(), 12u);
    EXPECT_TRUE(st.worker_pooled);
    ASSERT_TRUE(pool.wait_until_full(10));
    const std::set<pid_t> after = testing::children();
    // One of the two went (exited and reaped), one new one came.
    EXPECT_EQ(after.size(), 2u);
    size_t kept = 0, fresh = 0;
    for (pid_t pid : after) {
      kept += before.count(pid);
      fresh += seen.insert(pid).second;
    }
    EXPECT_EQ(kept, 1u);
    EXPECT_EQ(fresh, 1u);
  }
  EXPECT_EQ(seen.size(), 6u);  // no pid served twice
  EXPECT_EQ(pool.found_dead(), 0u);
}

TEST(ImportWorkerPool, AWorkerKilledWhileIdleIsReplacedAndTheImportStillSucceeds) {
  ImportOptions o;
  ImportWorkerPool pool(2, o);
  o.worker_pool = &pool;
  ASSERT_TRUE(pool.wait_until_full(10));
  const std::set<pid_t> idle = testing::children();
  ASSERT_EQ(idle.size(), 2u);
  // One by a person, one as the OOM killer would: both SIGKILL, both dead before the
  // import asks (a worker killed during the hand-over is the import's error).
  for (pid_t pid : idle) ::kill(pid, SIGKILL);
  for (pid_t pid : idle) ASSERT_TRUE(eventually([&] { return process_state(pid) == 'Z'; }));

  ImportStats st;
  const ImportedMesh m = import_mesh(testing::binary_stl(testing::tiny_box()), o, &st);
  EXPECT_EQ(m.mesh.faces.size(), 12u);
  EXPECT_FALSE(st.worker_pooled);  // both dead: it started its own
  EXPECT_EQ(pool.found_dead(), 2u);
  ASSERT_TRUE(pool.wait_until_full(10));
  const std::set<pid_t> now = testing::children();
  EXPECT_EQ(now.size(), 2u);
  for (pid_t pid : idle) EXPECT_EQ(now.count(pid), 0u) << "a dead worker was not reaped";

  // The replacements serve.
  ImportStats again;
  o.format = MeshFormat::obj;
  EXPECT_EQ(import_mesh(testing::obj(testing::tiny_box()), o, &again).mesh.faces.size(), 12u);
  EXPECT_TRUE(again.worker_pooled);
}

TEST(ImportWorkerPool, TheWallClockLimitCountsFromTheHandOverNotTheStart) {
  ImportOptions o;
  o.limits.worker_seconds = 0.3;
  ImportWorkerPool pool(1, o);
  o.worker_pool = &pool;
  ASSERT_TRUE(pool.wait_until_full(10));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));  // twice the limit, idle
  ImportStats st;
  EXPECT_EQ(import_mesh(testing::binary_stl(testing::tiny_box()), o, &st).mesh.faces.size(), 12u);
  EXPECT_TRUE(st.worker_pooled);
  EXPECT_LT(st.worker_seconds, 0.3);
}

TEST(ImportWorkerPool, AHangingPooledWorkerIsKilledAtTheLimitWithTheSameError) {
  ImportOptions o;
  o.worker_path = testing::shell_script("ready_then_hang.sh", kReadyThenHang);
  o.limits.worker_seconds = 0.5;
  {
    ImportWorkerPool pool(1, o);
    o.worker_pool = &pool;
    ASSERT_TRUE(pool.wait_until_full(10));
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    ImportStats st;
    const auto t = Clock::now();
    try {
      import_mesh(testing::binary_stl(testing::tiny_box()), o, &st);
      FAIL();
    } catch (const InputError& e) {
      EXPECT_EQ(e.kind(), InputErrorKind::too_large);
      EXPECT_NE(std::string(e.what()).find("took longer than 0.5 s"), std::string::npos)
          << e.what();
    }
    const double waited = std::chrono::duration<double>(Clock::now() - t).count();
    EXPECT_TRUE(st.worker_pooled);
    EXPECT_GE(waited, 0.5);
    EXPECT_LT(waited, 1.5);
  }
  EXPECT_FALSE(testing::has_children());
}

TEST(ImportWorkerPool, TheMemoryLimitOfAPooledWorkerTurnsIntoTooLarge) {
  if (kSanitizerBuild) GTEST_SKIP() << "no address-space limit under a sanitizer (sanitizers.h)";
  ImportOptions o;
  o.limits.worker_memory_bytes = size_t{48} << 20;  // as ImportWorker.TheMemoryLimit...
  ImportWorkerPool pool(1, o);
  o.worker_pool = &pool;
  ASSERT_TRUE(pool.wait_until_full(10));
  ImportStats st;
  try {
    import_mesh(testing::binary_stl(testing::tiny_sphere(400, 250)), o, &st);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_EQ(e.kind(), InputErrorKind::too_large);
    EXPECT_NE(std::string(e.what()).find("48 MiB"), std::string::npos) << e.what();
  }
  EXPECT_TRUE(st.worker_pooled);
}

TEST(ImportWorkerPool, OtherLimitsGetAWorkerOfTheirOwn) {
  ImportOptions o;
  ImportWorkerPool pool(1, o);
  ASSERT_TRUE(pool.wait_until_full(10));
  for (int change = 0; change < 2; ++change) {
    ImportOptions other = o;
    other.worker_pool = &pool;
    if (change == 0) other.limits.worker_memory_bytes /= 2;
    if (change == 1) other.limits.worker_seconds += 1;  // another CPU limit
    ImportStats st;
    EXPECT_EQ(import_mesh(testing::binary_stl(testing::tiny_box()), other, &st).mesh.faces.size(),
              12u);
    EXPECT_FALSE(st.worker_pooled);
    EXPECT_EQ(pool.idle(), 1u);
  }
  // A shorter wall clock within the same whole CPU second is the same worker.
  ImportOptions shorter = o;
  shorter.worker_pool = &pool;
  shorter.limits.worker_seconds = 9.5;
  ImportStats st;
  import_mesh(testing::binary_stl(testing::tiny_box()), shorter, &st);
  EXPECT_TRUE(st.worker_pooled);
}

TEST(ImportWorkerPool, DestroyingItKillsAndReapsEveryIdleWorker) {
  {
    ImportWorkerPool pool(3, ImportOptions{});
    ASSERT_TRUE(pool.wait_until_full(10));
    EXPECT_EQ(testing::children().size(), 3u);
  }
  EXPECT_FALSE(testing::has_children());
  {
    ImportWorkerPool pool(2, ImportOptions{});  // destroyed while it is still starting them
  }
  EXPECT_FALSE(testing::has_children());
}

TEST(ImportWorkerPool, AWorkerThatCannotStartIsTriedOncePerImportNotInALoop) {
  ImportOptions o;
  o.worker_path = "/nonexistent/quadgrasp-import";
  ImportWorkerPool pool(2, o);
  o.worker_pool = &pool;
  ASSERT_TRUE(eventually([&] { return pool.failed_starts() == 1; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(pool.failed_starts(), 1u);
  EXPECT_EQ(pool.idle(), 0u);
  testing::expect_missing_worker_error(o);
  ASSERT_TRUE(eventually([&] { return pool.failed_starts() == 2; }));
  std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(pool.failed_starts(), 2u);
}

TEST(ImportWorkerPool, ConcurrentImportsThroughThePoolAgreeAndLeaveNothingBehind) {
  const std::string stl = testing::binary_stl(testing::tiny_sphere(12, 16));
  const std::string obj = testing::obj(testing::tiny_sphere(12, 16));
  ImportOptions stl_options;
  const std::string id = import_mesh(stl, stl_options).info.mesh_id;
  const size_t fds_before = testing::open_descriptors();
  std::atomic<int> agreed{0}, pooled{0};
  {
    ImportWorkerPool pool(2, stl_options);
    ASSERT_TRUE(pool.wait_until_full(10));
    std::vector<std::thread> threads;
    for (int t = 0; t < 4; ++t)
      threads.emplace_back([&, t] {
        for (int i = 0; i < 5; ++i) {
          ImportOptions o;
          o.worker_pool = &pool;
          const bool use_obj = (t + i) % 2;
          o.format = use_obj ? MeshFormat::obj : MeshFormat::stl;
          ImportStats st;
          if (import_mesh(use_obj ? obj : stl, o, &st).info.mesh_id == id) ++agreed;
          pooled += st.worker_pooled;
        }
      });
    for (std::thread& t : threads) t.join();
  }
  EXPECT_EQ(agreed, 20);
  EXPECT_GT(pooled, 0);
  EXPECT_EQ(testing::open_descriptors(), fds_before);
  EXPECT_FALSE(testing::has_children());
}

}  // namespace quadgrasp
