// server/service/shared_store.h against a real redis-server (tests/support/redis_process.h):
// a mesh written is read back; a corrupt or foreign value is a counted miss; a Redis that
// is down or hangs costs a call at most one timeout and is used again once it is back.
#include "server/service/shared_store.h"

#include <gtest/gtest.h>

#include <chrono>
#include <thread>

#include "core/import/mesh_canonical.h"
#include "core/segmentation/segmentation.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/redis_process.h"

namespace quadgrasp::server {
namespace {

using testing::RedisProcess;
using Clock = std::chrono::steady_clock;

ImportedMesh canonical_sphere(double radius_m) {
  const Mesh sphere = make_sphere(radius_m);
  return canonical_mesh(sphere.vertices, sphere.faces, LengthUnit::m, ImportLimits{});
}

StoreSettings settings_for(const RedisProcess& redis, double timeout_seconds = 0.5) {
  StoreSettings s;
  s.redis = redis.options(timeout_seconds);
  s.retry_seconds = 0.2;
  return s;
}

double counter(const Metrics& metrics, const std::string& name) {
  const std::string text = metrics.render({});
  const size_t at = text.find("\n" + name + " ");
  return at == std::string::npos ? -1 : std::stod(text.substr(at + name.size() + 2));
}

class SharedStoreTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!RedisProcess::available()) GTEST_SKIP() << RedisProcess::kBinary << " is not installed";
  }
};

TEST_F(SharedStoreTest, AMeshWrittenIsReadBackChecked) {
  RedisProcess redis;
  Metrics metrics;
  SharedStore store(settings_for(redis), metrics);
  const ImportedMesh m = canonical_sphere(0.03);
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));
  store.put_mesh(m);
  const auto back = store.get_mesh(m.info.mesh_id);
  ASSERT_TRUE(back);
  EXPECT_EQ(back->mesh.vertices, m.mesh.vertices);
  EXPECT_EQ(back->mesh.faces, m.mesh.faces);
  EXPECT_EQ(counter(metrics, "quadgrasp_store_writes_total"), 1);
  EXPECT_EQ(counter(metrics, "quadgrasp_store_hits_total"), 1);
  EXPECT_EQ(counter(metrics, "quadgrasp_store_misses_total"), 1);
  EXPECT_TRUE(store.erase_mesh(m.info.mesh_id));
  EXPECT_FALSE(store.erase_mesh(m.info.mesh_id));
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));
}

TEST_F(SharedStoreTest, ValuesExpire) {
  RedisProcess redis;
  Metrics metrics;
  StoreSettings s = settings_for(redis);
  s.ttl_seconds = 0.3;
  SharedStore store(s, metrics);
  const ImportedMesh m = canonical_sphere(0.03);
  store.put_mesh(m);
  EXPECT_TRUE(store.get_mesh(m.info.mesh_id));
  std::this_thread::sleep_for(std::chrono::milliseconds(600));
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));
}

TEST_F(SharedStoreTest, ACorruptOrForeignValueIsACountedMiss) {
  RedisProcess redis;
  Metrics metrics;
  std::vector<std::string> logged;
  SharedStore store(
      settings_for(redis), metrics,
      [&](const std::string& status, const std::string&) { logged.push_back(status); });
  const ImportedMesh a = canonical_sphere(0.03), b = canonical_sphere(0.04);
  store.put_mesh(a);
  store.put_mesh(b);
  RedisClient raw(redis.options());
  const std::string key = SharedStore::mesh_key(a.info.mesh_id);
  std::string value = *raw.get(key);
  value[value.size() / 2] ^= 1;  // one bit of one coordinate
  raw.set(key, value, 60000);
  EXPECT_FALSE(store.get_mesh(a.info.mesh_id));
  raw.set(key, *raw.get(SharedStore::mesh_key(b.info.mesh_id)), 60000);  // b's under a's id
  EXPECT_FALSE(store.get_mesh(a.info.mesh_id));
  raw.set(key, "not a mesh at all", 60000);
  EXPECT_FALSE(store.get_mesh(a.info.mesh_id));
  EXPECT_EQ(counter(metrics, "quadgrasp_store_rejected_total"), 3);
  EXPECT_EQ(logged, (std::vector<std::string>{"rejected", "rejected", "rejected"}));
  EXPECT_TRUE(store.get_mesh(b.info.mesh_id));  // the others are untouched
  store.put_mesh(a);                            // written again: good again
  EXPECT_TRUE(store.get_mesh(a.info.mesh_id));
}

TEST_F(SharedStoreTest, ARedisThatDiesIsAMissAndIsUsedAgainOnceBack) {
  auto redis = std::make_unique<RedisProcess>();
  Metrics metrics;
  std::vector<std::string> logged;
  SharedStore store(
      settings_for(*redis), metrics,
      [&](const std::string& status, const std::string&) { logged.push_back(status); });
  const ImportedMesh m = canonical_sphere(0.03);
  store.put_mesh(m);
  ASSERT_TRUE(store.reachable());
  redis->kill();
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));  // refused at once
  EXPECT_FALSE(store.up());
  EXPECT_FALSE(store.reachable());
  EXPECT_GE(counter(metrics, "quadgrasp_store_errors_total"), 1);
  store.put_mesh(m);  // within the retry interval: not even tried
  EXPECT_GE(counter(metrics, "quadgrasp_store_skipped_total"), 1);
  redis->start();                                               // the same socket, empty
  std::this_thread::sleep_for(std::chrono::milliseconds(250));  // past retry_seconds
  EXPECT_TRUE(store.reachable());
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));  // a Redis that restarted holds nothing
  store.put_mesh(m);
  EXPECT_TRUE(store.get_mesh(m.info.mesh_id));
  EXPECT_EQ(logged, (std::vector<std::string>{"unreachable", "reachable"}));
}

TEST_F(SharedStoreTest, ARestartBetweenCallsIsNotAFailure) {
  RedisProcess redis;
  Metrics metrics;
  SharedStore store(settings_for(redis), metrics);
  const ImportedMesh m = canonical_sphere(0.03);
  store.put_mesh(m);  // leaves an idle connection that the restart closes
  redis.kill();
  redis.start();
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));  // retried on a new connection: a miss
  EXPECT_TRUE(store.up());
  EXPECT_EQ(counter(metrics, "quadgrasp_store_errors_total"), 0);
  EXPECT_EQ(counter(metrics, "quadgrasp_store_misses_total"), 1);
}

TEST_F(SharedStoreTest, ASegmentationWrittenIsReadBackForItsMeshAndLevels) {
  RedisProcess redis;
  Metrics metrics;
  SharedStore store(settings_for(redis), metrics);
  const ImportedMesh m = canonical_sphere(0.03);
  SegmentationOptions options;
  const Segmentation s = segment(m.mesh, options);
  EXPECT_FALSE(store.get_segmentation(m, "k", options.levels_m));
  store.put_segmentation(s, m, "k");
  const auto back = store.get_segmentation(m, "k", options.levels_m);
  ASSERT_TRUE(back);
  ASSERT_EQ(back->levels.size(), s.levels.size());
  EXPECT_EQ(back->levels[0].clusters.size(), s.levels[0].clusters.size());
  EXPECT_FALSE(store.get_segmentation(m, "other", options.levels_m));
  RedisClient raw(redis.options());
  raw.set(SharedStore::segmentation_key(m.info.mesh_id, "k"), "garbage", 60000);
  EXPECT_FALSE(store.get_segmentation(m, "k", options.levels_m));
  EXPECT_EQ(counter(metrics, "quadgrasp_store_rejected_total"), 1);
}

TEST_F(SharedStoreTest, OneCallerHoldsTheSegmentationLockUntilItReleasesOrItExpires) {
  RedisProcess redis;
  Metrics metrics;
  SharedStore a(settings_for(redis), metrics), b(settings_for(redis), metrics);
  using Lock = SharedStore::Lock;
  EXPECT_EQ(a.lock_segmentation("id", "k", "token-a", 60000), Lock::held);
  EXPECT_EQ(b.lock_segmentation("id", "k", "token-b", 60000), Lock::busy);
  EXPECT_EQ(b.lock_segmentation("id", "other", "token-b", 60000), Lock::held);
  b.unlock_segmentation("id", "k", "token-b");  // not b's: a keeps it
  EXPECT_EQ(b.lock_segmentation("id", "k", "token-b", 60000), Lock::busy);
  a.unlock_segmentation("id", "k", "token-a");
  EXPECT_EQ(b.lock_segmentation("id", "k", "token-b", 200), Lock::held);
  std::this_thread::sleep_for(std::chrono::milliseconds(400));  // b died holding it
  EXPECT_EQ(a.lock_segmentation("id", "k", "token-a", 60000), Lock::held);
  redis.kill();
  EXPECT_EQ(a.lock_segmentation("id", "k", "token-a", 60000), Lock::unavailable);
}

TEST_F(SharedStoreTest, ARedisThatHangsCostsOneTimeoutThenIsSkipped) {
  RedisProcess redis;
  Metrics metrics;
  SharedStore store(settings_for(redis, 0.1), metrics);
  const ImportedMesh m = canonical_sphere(0.03);
  store.put_mesh(m);
  redis.pause();
  auto start = Clock::now();
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));
  const double first = std::chrono::duration<double>(Clock::now() - start).count();
  EXPECT_GE(first, 0.09);
  EXPECT_LT(first, 2.0);
  start = Clock::now();
  EXPECT_FALSE(store.get_mesh(m.info.mesh_id));  // skipped: no second timeout
  EXPECT_LT(std::chrono::duration<double>(Clock::now() - start).count(), 0.05);
  redis.resume();
  std::this_thread::sleep_for(std::chrono::milliseconds(250));
  EXPECT_TRUE(store.reachable());
  EXPECT_TRUE(store.get_mesh(m.info.mesh_id));  // the half-read connection was dropped
}

TEST_F(SharedStoreTest, AuthenticatesWithThePassword) {
  RedisProcess redis("s3cret-pw");
  Metrics metrics;
  SharedStore store(settings_for(redis), metrics);
  const ImportedMesh m = canonical_sphere(0.03);
  store.put_mesh(m);
  EXPECT_TRUE(store.get_mesh(m.info.mesh_id));
  StoreSettings wrong = settings_for(redis);
  wrong.redis.password = "wrong";
  SharedStore refused(wrong, metrics);
  EXPECT_FALSE(refused.get_mesh(m.info.mesh_id));
  EXPECT_FALSE(refused.reachable());
}

TEST_F(SharedStoreTest, SelectsTheDatabase) {
  RedisProcess redis;
  Metrics metrics;
  StoreSettings one = settings_for(redis), two = settings_for(redis);
  two.redis.address.db = 2;
  SharedStore a(one, metrics), b(two, metrics);
  const ImportedMesh m = canonical_sphere(0.03);
  a.put_mesh(m);
  EXPECT_TRUE(a.get_mesh(m.info.mesh_id));
  EXPECT_FALSE(b.get_mesh(m.info.mesh_id));
}

}  // namespace
}  // namespace quadgrasp::server
