// The server's mesh cache on its own: LRU by bytes, single flight, source digests.
#include "server/service/mesh_cache.h"

#include <atomic>
#include <cstdio>
#include <future>
#include <thread>

#include <gtest/gtest.h>

#include "core/common/errors.h"
#include "core/shapes/mesh_generators.h"
#include "server/service/config.h"
#include "server/service/problem.h"

namespace quadgrasp::server {
namespace {

// An entry of `bytes` for mesh `id`, without segmenting anything.
std::shared_ptr<PreparedMesh> fake_entry(const std::string& id, size_t bytes) {
  auto imported = std::make_shared<ImportedMesh>();
  imported->info.mesh_id = id;
  auto p = std::make_shared<PreparedMesh>();
  p->imported = imported;
  p->levels = {0.001};
  p->bytes = bytes;
  return p;
}

MeshCache::Entry put(MeshCache& cache, const std::string& id, size_t bytes,
                     const std::string& levels = "0.001") {
  MeshCache::Outcome outcome;
  return cache.get_or_make(
      id, levels, [&] { return fake_entry(id, bytes); }, &outcome);
}

// Room for three entries of 300 bytes with their meshes.
size_t room_for_three() {
  return 3 * (300 + estimate_bytes(fake_entry("a", 0)->imported.operator*())) + 10;
}

TEST(MeshCache, EvictsTheLeastRecentlyUsedToStayUnderItsBytes) {
  MeshCache cache(room_for_three());
  put(cache, "a", 300);
  put(cache, "b", 300);
  put(cache, "c", 300);
  EXPECT_EQ(cache.entries(), 3u);
  EXPECT_LE(cache.bytes(), cache.capacity());
  ASSERT_TRUE(cache.find("a", "0.001"));  // a is now the most recently used
  put(cache, "d", 300);                   // evicts b
  EXPECT_TRUE(cache.find("a", "0.001"));
  EXPECT_FALSE(cache.find("b", "0.001"));
  EXPECT_FALSE(cache.find_mesh("b"));
  EXPECT_TRUE(cache.find("c", "0.001"));
  EXPECT_TRUE(cache.find("d", "0.001"));
  EXPECT_EQ(cache.evictions(), 1u);
  EXPECT_LE(cache.bytes(), cache.capacity());
}

TEST(MeshCache, AnEntryLargerThanTheCacheIsServedButNotKept) {
  MeshCache cache(1000);
  put(cache, "a", 300);
  auto huge = put(cache, "huge", 5000);
  ASSERT_TRUE(huge);
  EXPECT_EQ(huge->bytes, 5000u);
  EXPECT_FALSE(cache.find("huge", "0.001"));
  EXPECT_TRUE(cache.find("a", "0.001"));  // nothing evicted for it
}

TEST(MeshCache, EntriesOfOneMeshShareItAndEraseDropsThemAll) {
  MeshCache cache(10000);
  put(cache, "a", 100, "0.001");
  put(cache, "a", 100, "0.002");
  EXPECT_EQ(cache.meshes(), 1u);
  EXPECT_EQ(cache.entries(), 2u);
  const auto info = cache.describe("a");
  ASSERT_TRUE(info);
  EXPECT_EQ(info->segmentations.size(), 2u);
  EXPECT_TRUE(cache.erase("a"));
  EXPECT_FALSE(cache.erase("a"));
  EXPECT_EQ(cache.entries(), 0u);
  EXPECT_EQ(cache.bytes(), 0u);
}

TEST(MeshCache, ConcurrentRequestsForOneMissingEntryMakeItOnce) {
  MeshCache cache(1 << 20);
  std::atomic<int> made{0};
  std::vector<std::future<MeshCache::Outcome>> calls;
  for (int i = 0; i < 8; ++i)
    calls.push_back(std::async(std::launch::async, [&] {
      MeshCache::Outcome outcome;
      cache.get_or_make(
          "m", "0.001",
          [&] {
            ++made;
            std::this_thread::sleep_for(std::chrono::milliseconds(200));
            return fake_entry("m", 100);
          },
          &outcome);
      return outcome;
    }));
  int made_here = 0;
  for (auto& c : calls) made_here += c.get() == MeshCache::Outcome::made;
  EXPECT_EQ(made.load(), 1);
  EXPECT_EQ(made_here, 1);
}

TEST(MeshCache, AFailedMakeIsSharedWithItsWaitersAndNotRemembered) {
  MeshCache cache(1 << 20);
  auto failing = [&] {
    MeshCache::Outcome outcome;
    return cache.get_or_make(
        "m", "0.001",
        [&]() -> std::shared_ptr<PreparedMesh> {
          std::this_thread::sleep_for(std::chrono::milliseconds(100));
          throw Overloaded("busy");
        },
        &outcome);
  };
  auto a = std::async(std::launch::async, failing);
  auto b = std::async(std::launch::async, failing);
  EXPECT_THROW(a.get(), Overloaded);
  EXPECT_THROW(b.get(), Overloaded);
  EXPECT_TRUE(put(cache, "m", 100));  // tried again, and made
}

TEST(MeshCache, SourceDigestsNameAHeldMeshUntilItIsEvicted) {
  MeshCache cache(1000);
  MeshCache::Outcome outcome;
  const MeshCache::SourceFacts facts{3, 5, 12};  // the file's dropped, repeated, reoriented faces
  cache.get_or_make(
      "a", "0.001", [&] { return fake_entry("a", 600); }, &outcome, "digest-of-a.stl", &facts);
  const auto source = cache.source("digest-of-a.stl");
  ASSERT_TRUE(source);
  EXPECT_EQ(source->mesh_id, "a");
  EXPECT_EQ(source->facts.degenerate_faces_dropped, 3u);
  EXPECT_EQ(source->facts.duplicate_faces_dropped, 5u);
  EXPECT_EQ(source->facts.faces_reoriented, 12u);
  put(cache, "b", 600);  // evicts a
  EXPECT_FALSE(cache.source("digest-of-a.stl"));
}

// An entry made for real (segmentation, planning context) of a shape.
MeshCache::Entry put_prepared(MeshCache& cache, const std::string& id, Mesh mesh) {
  auto imported = std::make_shared<ImportedMesh>();
  imported->mesh = std::move(mesh);
  imported->info.mesh_id = id;
  MeshCache::Outcome outcome;
  return cache.get_or_make(
      id, "0.002", [&] { return prepare_mesh(imported, {0.002}, Deadline()); }, &outcome);
}

// Plans with a new friction each time (each one memoised) and charges the memo.
void plan_and_charge(MeshCache& cache, const MeshCache::Entry& entry, int times,
                     double first_friction) {
  for (int i = 0; i < times; ++i) {
    PlanOptions options;
    options.gripper.friction = first_friction + 0.01 * i;
    plan(entry->context, options);
    cache.charge_memo(entry);
  }
}

TEST(MeshCache, MemoisedPlansAreChargedToTheirEntry) {
  MeshCache cache(size_t{1} << 30);
  const auto entry = put_prepared(cache, "hourglass", make_hourglass(0.02, 0.03, 0.05, 0.5));
  ASSERT_TRUE(cache.find("hourglass", "0.002"));
  const size_t before = cache.bytes();
  const size_t empty_memo = plan_memo_bytes(entry->context);
  size_t last = before;
  for (int i = 0; i < 3; ++i) {
    plan_and_charge(cache, entry, 1, 0.5 + 0.01 * i);
    EXPECT_GT(cache.bytes(), last) << "plan " << i << " was memoised but not counted";
    last = cache.bytes();
  }
  const size_t memo = plan_memo_bytes(entry->context);
  EXPECT_EQ(cache.bytes() - before, memo - empty_memo);
  std::printf("plan memo: %zu bytes for 3 plans of %zu grasps: %.0f bytes per memoised plan\n",
              memo - empty_memo, plan(entry->context, PlanOptions{}).grasps.size(),
              double(memo - empty_memo) / 3);
  // Answered from the memo: nothing new to count.
  plan_and_charge(cache, entry, 1, 0.5);
  EXPECT_EQ(cache.bytes(), last);
  const auto info = cache.describe("hourglass");
  ASSERT_TRUE(info);
  EXPECT_EQ(info->segmentations.at(0).bytes, entry->bytes + memo);
  // The memo keeps 32 plans: its bytes stop growing.
  plan_and_charge(cache, entry, 33, 0.6);
  const size_t full = cache.bytes();
  plan_and_charge(cache, entry, 5, 0.2);
  EXPECT_NEAR(double(cache.bytes()), double(full), 0.05 * double(full - before));
  EXPECT_TRUE(cache.erase("hourglass"));
  EXPECT_EQ(cache.bytes(), 0u);
}

TEST(MeshCache, GrowingMemosEvictTheLeastRecentlyUsedToKeepTheBound) {
  MeshCache probe(size_t{1} << 30);
  put_prepared(probe, "sphere", make_sphere(0.04));
  put_prepared(probe, "hourglass", make_hourglass(0.02, 0.03, 0.05, 0.5));
  // Room for both entries and a little memo, not for ten plans.
  MeshCache cache(probe.bytes() + 2000);
  put_prepared(cache, "sphere", make_sphere(0.04));
  const auto hourglass = put_prepared(cache, "hourglass", make_hourglass(0.02, 0.03, 0.05, 0.5));
  ASSERT_EQ(cache.entries(), 2u);
  for (int i = 0; i < 10; ++i) {
    plan_and_charge(cache, hourglass, 1, 0.5 + 0.01 * i);
    EXPECT_LE(cache.bytes(), cache.capacity());
  }
  EXPECT_FALSE(cache.find("sphere", "0.002"))
      << "the least recently used entry was kept over the bound";
  EXPECT_TRUE(cache.find("hourglass", "0.002"));
  EXPECT_EQ(cache.evictions(), 1u);
  // An entry whose memo alone outgrows the whole cache goes too.
  MeshCache one(size_t{1} << 30);
  put_prepared(one, "hourglass", make_hourglass(0.02, 0.03, 0.05, 0.5));
  MeshCache small(one.bytes() + 2000);
  const auto alone = put_prepared(small, "hourglass", make_hourglass(0.02, 0.03, 0.05, 0.5));
  ASSERT_TRUE(small.find("hourglass", "0.002"));
  for (int i = 0; i < 32 && small.entries(); ++i) plan_and_charge(small, alone, 1, 0.5 + 0.01 * i);
  EXPECT_EQ(small.entries(), 0u);
  // Shelved, not dropped: its mesh and segmentation are a small part of it.
  EXPECT_EQ(small.shelved(), 1u);
  EXPECT_TRUE(small.find_mesh("hourglass"));
  EXPECT_LT(small.bytes(), one.bytes() / 4);
}

// Two tiers: an evicted entry keeps its mesh and segmentation (shelved), and the entry
// rebuilt from them plans exactly as the one evicted did.
TEST(MeshCache, EvictedEntriesAreShelvedAndRebuiltFromTheirSegmentation) {
  MeshCache probe(size_t{1} << 30);
  const auto sphere_alone = put_prepared(probe, "sphere", make_sphere(0.04));
  // Room for one whole entry and a shelved one, not for two whole ones.
  MeshCache cache(probe.bytes() * 3 / 2);
  const auto sphere = put_prepared(cache, "sphere", make_sphere(0.04));
  put_prepared(cache, "other sphere", make_sphere(0.05));
  EXPECT_FALSE(cache.find("sphere", "0.002"));
  EXPECT_TRUE(cache.find("other sphere", "0.002"));
  EXPECT_EQ(cache.entries(), 1u);
  EXPECT_EQ(cache.shelved(), 1u);
  EXPECT_EQ(cache.evictions(), 1u);
  EXPECT_EQ(cache.meshes(), 2u);
  EXPECT_LE(cache.bytes(), cache.capacity());
  const auto shelf = cache.shelved("sphere", "0.002");
  ASSERT_TRUE(shelf);
  EXPECT_EQ(shelf->segmentation, sphere->segmentation);  // kept, not copied
  EXPECT_EQ(shelf->imported, sphere->imported);
  const auto info = cache.describe("sphere");
  ASSERT_TRUE(info);
  ASSERT_EQ(info->segmentations.size(), 1u);
  EXPECT_TRUE(info->segmentations[0].shelved);
  // The shelved entry costs its segmentation, a small part of the whole.
  EXPECT_LT(info->segmentations[0].bytes, sphere->bytes / 4);
  EXPECT_GE(info->segmentations[0].bytes, sphere->segmentation_bytes);

  MeshCache::Outcome outcome;
  const auto rebuilt = cache.get_or_make(
      "sphere", "0.002",
      [&] { return prepare_mesh(shelf->imported, {0.002}, Deadline(), shelf->segmentation); },
      &outcome);
  EXPECT_EQ(outcome, MeshCache::Outcome::made);
  EXPECT_EQ(cache.restores(), 1u);
  EXPECT_TRUE(cache.find("sphere", "0.002"));
  EXPECT_FALSE(cache.find("other sphere", "0.002"));  // shelved in its turn
  EXPECT_EQ(cache.shelved(), 1u);
  EXPECT_FALSE(cache.shelved("sphere", "0.002"));
  EXPECT_EQ(rebuilt->segmentation, sphere->segmentation);
  EXPECT_EQ(rebuilt->bytes, sphere->bytes);
  const PlanResult a = plan(sphere->context, PlanOptions{}),
                   b = plan(rebuilt->context, PlanOptions{});
  ASSERT_EQ(a.grasps.size(), b.grasps.size());
  ASSERT_FALSE(a.grasps.empty());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_TRUE(a.grasps[i].X_OG.isApprox(b.grasps[i].X_OG, 0)) << i;
    EXPECT_EQ(a.grasps[i].stability_index, b.grasps[i].stability_index) << i;
  }
  EXPECT_TRUE(cache.erase("other sphere"));  // a shelved one too
  EXPECT_EQ(cache.shelved(), 0u);
  EXPECT_EQ(cache.meshes(), 1u);
}

// Whole entries are shelved before any shelved one is dropped, but the shelf keeps to
// its quarter of the bound: a working set of whole entries is not shelved for meshes
// nobody asks for.
TEST(MeshCache, TheShelfKeepsToItsShareAndWholeEntriesKeepTheRest) {
  MeshCache probe(size_t{1} << 30);
  put_prepared(probe, "probe", make_sphere(0.04));
  const size_t whole = probe.bytes();
  MeshCache cache(whole * 16 / 5);  // three quarters hold two whole entries
  const auto name = [](int k) { return "sphere " + std::to_string(k); };
  int k = 0;
  for (; k < 60 && cache.shelf_drops() < 3; ++k) {
    put_prepared(cache, name(k), make_sphere(0.04 + 1e-4 * k));
    ASSERT_LE(cache.bytes(), cache.capacity());
  }
  EXPECT_EQ(cache.shelf_drops(), 3u) << "after " << k << " meshes";
  EXPECT_EQ(cache.entries(), 2u);  // not one whole entry and a shelf of the rest
  EXPECT_GE(cache.shelved(), 3u);
  size_t shelf_bytes = 0;
  for (int i = 0; i < k; ++i)
    if (auto info = cache.describe(name(i)))
      for (const auto& s : info->segmentations)
        if (s.shelved) shelf_bytes += s.bytes;
  EXPECT_LE(shelf_bytes, cache.shelf_capacity());
  // The most recent whole, the oldest shelved gone.
  EXPECT_TRUE(cache.find(name(k - 1), "0.002"));
  EXPECT_TRUE(cache.shelved(name(k - 3), "0.002"));
  EXPECT_FALSE(cache.find_mesh(name(0)));
  EXPECT_FALSE(cache.find_mesh(name(2)));
  EXPECT_TRUE(cache.find_mesh(name(3)));
}

// The shelf's share is the caller's: none drops an evicted entry at once, a whole cache
// of shelf keeps every evicted entry that fits.
TEST(MeshCache, TheShelfsShareIsTheCallers) {
  MeshCache probe(size_t{1} << 30);
  put_prepared(probe, "probe", make_sphere(0.04));
  const size_t whole = probe.bytes();
  const auto name = [](int k) { return "sphere " + std::to_string(k); };
  for (size_t percent : {size_t{0}, size_t{100}}) {
    MeshCache cache(whole * 16 / 5, percent);
    EXPECT_NEAR(double(cache.shelf_capacity()), double(cache.capacity()) * percent / 100, 1);
    for (int k = 0; k < 12; ++k) {
      put_prepared(cache, name(k), make_sphere(0.04 + 1e-4 * k));
      ASSERT_LE(cache.bytes(), cache.capacity());
    }
    EXPECT_GE(cache.entries(), 1u) << percent << " %";
    if (percent == 0) {
      EXPECT_EQ(cache.shelved(), 0u);
      EXPECT_FALSE(cache.find_mesh(name(0)));
    } else {
      EXPECT_GE(cache.shelved(), 8u);  // ~60 B a face shelved against ~0.9 KB whole
      EXPECT_TRUE(cache.shelved(name(0), "0.002"));
    }
  }
}

TEST(MeshCache, TheServersDefaultShelfIsTheCaches) {
  EXPECT_EQ(ServeConfig{}.cache_shelf_percent, MeshCache::kShelfPercent);
}

TEST(MeshCache, PreparedEntriesEstimateTheirMemory) {
  auto imported = std::make_shared<ImportedMesh>();
  imported->mesh = make_sphere(0.04);
  imported->info.mesh_id = "sphere";
  const auto p = prepare_mesh(imported, {0.001, 0.002}, Deadline());
  const size_t faces = imported->mesh.faces.size();
  // The ray BVH (its faces 16 B each, their vertices, its nodes), FCL's model (~180 B a
  // face) and the levels (the clusters' lists, a cluster id per face and level); not
  // the face moments (328 B a face: each plan computes those it needs).
  const TriangleBvh& bvh = p->context.mesh_surface.bvh;
  const size_t rays = bvh.faces.capacity() * sizeof(bvh.faces[0]) +
                      bvh.vertices.capacity() * sizeof(bvh.vertices[0]) +
                      bvh.nodes.capacity() * sizeof(bvh.nodes[0]);
  const size_t fcl = object_collision_model_bytes(*p->context.collision);
  EXPECT_GE(rays, faces * 16);
  EXPECT_GT(p->bytes, rays + fcl + faces * 2 * 4);
  EXPECT_LT(p->bytes, rays + fcl + faces * 2 * 40) << p->bytes - rays - fcl << " B for " << faces;
  EXPECT_EQ(p->segmentation->levels.size(), 2u);
  EXPECT_EQ(p->context.mesh, &p->imported->mesh);
  EXPECT_EQ(p->context.segmentation, p->segmentation.get());
}

// The planning structures start when the segmentation's merging does: a segmentation
// that fails before (bad levels, a deadline already past) fails the preparation at once,
// and one on a pool still gets its structures.
TEST(MeshCache, APreparationWhoseSegmentationFailsEarlyThrowsItsError) {
  auto imported = std::make_shared<ImportedMesh>();
  imported->mesh = make_sphere(0.04);
  imported->info.mesh_id = "sphere";
  EXPECT_THROW(prepare_mesh(imported, {-0.001}, Deadline()), InputError);
  const Deadline past(Deadline::Clock::now() - std::chrono::seconds(1));
  EXPECT_THROW(prepare_mesh(imported, {0.002}, past), DeadlineExceeded);
}

TEST(MeshCache, APreparationOnAPoolHasTheSameLevelsAndItsStructures) {
  auto imported = std::make_shared<ImportedMesh>();
  imported->mesh = make_pet_bottle();
  imported->info.mesh_id = "bottle";
  ThreadPool pool(2);
  const auto alone = prepare_mesh(imported, {0.001, 0.002}, Deadline());
  const auto pooled = run_in_pool(pool, [&] {
    return prepare_mesh(imported, {0.001, 0.002}, Deadline(), nullptr, &pool);
  });
  ASSERT_EQ(pooled->segmentation->levels.size(), alone->segmentation->levels.size());
  for (size_t k = 0; k < alone->segmentation->levels.size(); ++k) {
    const auto &a = alone->segmentation->levels[k].clusters,
               &b = pooled->segmentation->levels[k].clusters;
    ASSERT_EQ(a.size(), b.size());
    for (size_t i = 0; i < a.size(); ++i) EXPECT_EQ(a[i].faces, b[i].faces);
  }
  ASSERT_TRUE(pooled->context.collision);
  EXPECT_EQ(pooled->context.mesh_surface.bvh.faces.size(), imported->mesh.faces.size());
  EXPECT_EQ(pooled->bytes, alone->bytes);
}

}  // namespace
}  // namespace quadgrasp::server
