#include "server/service/mesh_cache.h"

#include <algorithm>
#include <chrono>
#include <future>
#include <utility>

namespace quadgrasp::server {
namespace {

template <class T>
size_t capacity_bytes(const std::vector<T>& v) {
  return v.capacity() * sizeof(T);
}

size_t estimate_bytes(const Segmentation& s) {
  size_t bytes = sizeof(Segmentation) + capacity_bytes(s.levels);
  for (const auto& level : s.levels) {
    bytes += capacity_bytes(level.clusters) + capacity_bytes(level.boundaries);
    for (const auto& c : level.clusters)
      bytes += capacity_bytes(c.faces) + capacity_bytes(c.vertices);
    for (const auto& b : level.boundaries) bytes += capacity_bytes(b.vertices);
  }
  return bytes;
}

size_t estimate_bytes(const PlanningContext& c) {
  size_t bytes = sizeof(PlanningContext) + capacity_bytes(c.mesh_surface.bvh.nodes) +
                 capacity_bytes(c.mesh_surface.bvh.faces) +
                 capacity_bytes(c.mesh_surface.bvh.vertices) + capacity_bytes(c.cluster_of_face);
  for (const auto& level : c.cluster_of_face) bytes += capacity_bytes(level);
  if (c.collision) bytes += object_collision_model_bytes(*c.collision);
  if (c.face_order) bytes += c.face_order->bytes();
  return bytes;
}

constexpr size_t kMaxDigestsPerMesh = 8;

}  // namespace

size_t estimate_bytes(const ImportedMesh& m) {
  return sizeof(ImportedMesh) + capacity_bytes(m.mesh.vertices) + capacity_bytes(m.mesh.faces) +
         m.info.mesh_id.size();
}

std::shared_ptr<PreparedMesh> prepare_mesh(std::shared_ptr<const ImportedMesh> imported,
                                           const std::vector<double>& levels,
                                           const Deadline& deadline,
                                           std::shared_ptr<const Segmentation> known,
                                           ThreadPool* pool) {
  const auto start = std::chrono::steady_clock::now();
  auto p = std::make_shared<PreparedMesh>();
  p->imported = std::move(imported);
  p->levels = levels;
  SegmentationOptions options;
  options.levels_m = levels;
  // The mesh's planning structures (BVHs, FCL model: 46-75 ms for 19k faces in a cold
  // request) on one thread of their own while this one segments (85-125 ms): a cold
  // request waits for the longer of the two, not their sum. The segmentation is the
  // longer, so the pool's idle threads help it (its first fits and its levels): its
  // segment step 93-98 → 91 ms median, 3 runs side by side. The structures' own second
  // thread made the cold plan 10-15 ms slower (143 vs 133 ms median). The future's
  // destructor joins if segment() throws.
  const Mesh& mesh = p->imported->mesh;
  if (known) {
    p->segmentation = std::move(known);
    p->context = make_mesh_structures(mesh, StructureThreads::two);
  } else {
    // The structures' thread starts building when the segmentation's parallel part is
    // over (the sequential merging leaves the other core free), or not at all when
    // segment() throws first: the 19k bottle's segment step 88-106 → 79-96 ms median,
    // 5 runs side by side (4 faster, 1 the same).
    std::promise<bool> go;
    auto structures = std::async(std::launch::async, [&mesh, go_ahead = go.get_future()]() mutable {
      return go_ahead.get() ? make_mesh_structures(mesh, StructureThreads::one) : PlanningContext{};
    });
    bool told = false;
    const auto tell = [&](bool build) {
      if (!std::exchange(told, true)) go.set_value(build);
    };
    try {
      p->segmentation = std::make_shared<const Segmentation>(
          segment(mesh, options, deadline, pool, [&] { tell(true); }));
    } catch (...) {
      tell(false);
      throw;
    }
    tell(true);
    deadline.check();
    p->context = structures.get();
  }
  attach_segmentation(p->context, *p->segmentation);
  p->segmentation_bytes = estimate_bytes(*p->segmentation);
  p->bytes = sizeof(PreparedMesh) + p->segmentation_bytes + estimate_bytes(p->context);
  p->segment_ms =
      std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start).count();
  return p;
}

MeshCache::Entry MeshCache::find(const std::string& mesh_id, const std::string& levels_key) {
  std::lock_guard lock(mutex_);
  auto it = slots_.find(mesh_id + "|" + levels_key);
  if (it == slots_.end() || !it->second.entry) return nullptr;
  lru_.splice(lru_.begin(), lru_, it->second.lru);
  return it->second.entry;
}

std::optional<MeshCache::Shelved> MeshCache::shelved(const std::string& mesh_id,
                                                     const std::string& levels_key) {
  std::lock_guard lock(mutex_);
  auto it = slots_.find(mesh_id + "|" + levels_key);
  if (it == slots_.end() || !it->second.shelf) return std::nullopt;
  return Shelved{meshes_.at(mesh_id).imported, it->second.shelf};
}

std::shared_ptr<const ImportedMesh> MeshCache::find_mesh(const std::string& mesh_id) {
  std::lock_guard lock(mutex_);
  auto it = meshes_.find(mesh_id);
  return it == meshes_.end() ? nullptr : it->second.imported;
}

std::optional<MeshCache::Source> MeshCache::source(const std::string& digest) {
  std::lock_guard lock(mutex_);
  auto it = sources_.find(digest);
  if (it == sources_.end()) return std::nullopt;
  return it->second;
}

MeshCache::Entry MeshCache::get_or_make(const std::string& mesh_id, const std::string& levels_key,
                                        const std::function<std::shared_ptr<PreparedMesh>()>& make,
                                        Outcome* outcome, const std::string& digest,
                                        const SourceFacts* facts) {
  const std::string key = mesh_id + "|" + levels_key;
  bool ran = false, stored = true;
  Entry entry = find(mesh_id, levels_key);
  if (!entry) {
    stored = false;
    entry = flight_.run(key, [&]() -> Entry {
      // A leader that finished between find() above and run() stored it already.
      if (Entry earlier = find(mesh_id, levels_key)) return earlier;
      Entry fresh = make();
      ran = true;
      std::lock_guard lock(mutex_);
      insert_locked(key, fresh, digest, facts ? *facts : SourceFacts{});
      return fresh;
    });
  }
  if (!digest.empty() && !ran) {
    std::lock_guard lock(mutex_);
    if (auto it = meshes_.find(mesh_id); it != meshes_.end())
      remember_locked(it->second, digest, mesh_id, facts ? *facts : SourceFacts{});
  }
  if (outcome) *outcome = stored ? Outcome::stored : ran ? Outcome::made : Outcome::joined;
  return entry;
}

void MeshCache::insert_locked(const std::string& key, const Entry& entry, const std::string& digest,
                              const SourceFacts& facts) {
  const std::string& mesh_id = entry->imported->info.mesh_id;
  auto mesh = meshes_.find(mesh_id);
  const size_t mesh_bytes = mesh == meshes_.end() ? estimate_bytes(*entry->imported) : 0;
  auto existing = slots_.find(key);
  if (entry->bytes + mesh_bytes > capacity_ || (existing != slots_.end() && existing->second.entry))
    return;                        // too big to keep, or a race lost
  if (existing != slots_.end()) {  // shelved: whole again, where it was
    Slot& slot = existing->second;
    bytes_ -= slot.shelf_bytes, shelf_bytes_ -= slot.shelf_bytes;
    shelf_lru_.erase(slot.lru);
    lru_.push_front(key);
    slot.lru = lru_.begin();
    slot.entry = entry, slot.shelf.reset(), slot.levels.clear(), slot.shelf_bytes = 0;
    slot.memo_bytes = plan_memo_bytes(entry->context);
    bytes_ += entry->bytes + slot.memo_bytes;
    ++restores_;
    count_whole_locked(mesh->second, +1);
    remember_locked(mesh->second, digest, mesh_id, facts);
    evict_to_fit_locked(1);
    return;
  }
  if (mesh == meshes_.end()) {
    mesh = meshes_.emplace(mesh_id, MeshRecord{entry->imported, mesh_bytes, 0, 0, {}}).first;
    bytes_ += mesh_bytes;
  }
  count_whole_locked(mesh->second, +1);
  ++mesh->second.entries;
  remember_locked(mesh->second, digest, mesh_id, facts);
  lru_.push_front(key);
  const size_t memo_bytes = plan_memo_bytes(entry->context);
  Slot slot;
  slot.entry = entry, slot.mesh_id = mesh_id, slot.lru = lru_.begin(), slot.memo_bytes = memo_bytes;
  slots_.emplace(key, std::move(slot));
  bytes_ += entry->bytes + memo_bytes;
  evict_to_fit_locked(1);
}

void MeshCache::charge_memo(const Entry& entry) {
  std::lock_guard lock(mutex_);
  auto it = std::find_if(slots_.begin(), slots_.end(),
                         [&](const auto& s) { return s.second.entry == entry; });
  if (it == slots_.end()) return;  // evicted meanwhile, or never kept
  const size_t now = plan_memo_bytes(entry->context);
  bytes_ = bytes_ - it->second.memo_bytes + now;
  it->second.memo_bytes = now;
  evict_to_fit_locked(0);
}

void MeshCache::evict_to_fit_locked(size_t keep) {
  auto drop_shelved = [&] {
    remove_locked(shelf_lru_.back());
    ++shelf_drops_;
  };
  while (bytes_ > capacity_) {
    if (!shelf_lru_.empty() && shelf_bytes_ > shelf_capacity_) {
      drop_shelved();
    } else if (lru_.size() > keep) {
      const std::string key = lru_.back();
      if (!shelve_locked(key)) remove_locked(key);
      ++evictions_;
    } else if (!shelf_lru_.empty()) {
      drop_shelved();
    } else {
      break;
    }
  }
  // What shelving just added may put the shelf past its share with room to spare.
  while (!shelf_lru_.empty() && shelf_bytes_ > shelf_capacity_) drop_shelved();
}

bool MeshCache::shelve_locked(const std::string& key) {
  Slot& slot = slots_.at(key);
  const Entry& entry = slot.entry;
  // The slot's strings and levels, the segmentation and the shared pointer's block.
  const size_t shelf_bytes = sizeof(Slot) + key.capacity() +
                             entry->levels.capacity() * sizeof(double) + entry->segmentation_bytes +
                             4 * sizeof(void*);
  if (!entry->segmentation || shelf_bytes >= entry->bytes + slot.memo_bytes) return false;
  bytes_ -= entry->bytes + slot.memo_bytes;
  slot.shelf = entry->segmentation;
  slot.levels = entry->levels;
  slot.entry.reset();
  slot.memo_bytes = 0;
  slot.shelf_bytes = shelf_bytes;
  bytes_ += shelf_bytes, shelf_bytes_ += shelf_bytes;
  lru_.erase(slot.lru);
  shelf_lru_.push_front(key);
  slot.lru = shelf_lru_.begin();
  count_whole_locked(meshes_.at(slot.mesh_id), -1);
  return true;
}

void MeshCache::count_whole_locked(MeshRecord& mesh, int change) {
  // Held by shelved slots alone (some slot, none whole): counted in the shelf's bytes.
  if (change > 0 && mesh.whole++ == 0 && mesh.entries > 0) shelf_bytes_ -= mesh.bytes;
  if (change < 0 && --mesh.whole == 0) shelf_bytes_ += mesh.bytes;
}

void MeshCache::remove_locked(const std::string& key) {
  auto it = slots_.find(key);
  if (it == slots_.end()) return;
  bytes_ -= it->second.bytes();
  if (it->second.entry) {
    lru_.erase(it->second.lru);
  } else {
    shelf_bytes_ -= it->second.shelf_bytes;
    shelf_lru_.erase(it->second.lru);
  }
  auto mesh = meshes_.find(it->second.mesh_id);
  const bool whole = bool(it->second.entry);
  slots_.erase(it);
  if (mesh == meshes_.end()) return;
  if (whole) count_whole_locked(mesh->second, -1);  // the shelf's now, unless it goes below
  if (--mesh->second.entries == 0) {
    for (const auto& d : mesh->second.digests) sources_.erase(d);
    bytes_ -= mesh->second.bytes;
    shelf_bytes_ -= mesh->second.bytes;  // no whole slot was left
    meshes_.erase(mesh);
  }
}

void MeshCache::remember_locked(MeshRecord& record, const std::string& digest,
                                const std::string& mesh_id, const SourceFacts& facts) {
  if (digest.empty() || sources_.count(digest)) return;
  if (record.digests.size() >= kMaxDigestsPerMesh) {
    sources_.erase(record.digests.front());
    record.digests.erase(record.digests.begin());
  }
  record.digests.push_back(digest);
  sources_.emplace(digest, Source{mesh_id, facts});
}

std::optional<MeshCache::MeshInfo> MeshCache::describe(const std::string& mesh_id) {
  std::lock_guard lock(mutex_);
  auto mesh = meshes_.find(mesh_id);
  if (mesh == meshes_.end()) return std::nullopt;
  MeshInfo info{mesh->second.imported, mesh->second.bytes, {}};
  for (const auto& key : lru_) {
    const Slot& slot = slots_.at(key);
    if (slot.mesh_id == mesh_id)
      info.segmentations.push_back({slot.entry->levels, slot.bytes(), false});
  }
  for (const auto& key : shelf_lru_) {
    const Slot& slot = slots_.at(key);
    if (slot.mesh_id == mesh_id) info.segmentations.push_back({slot.levels, slot.bytes(), true});
  }
  return info;
}

bool MeshCache::erase(const std::string& mesh_id) {
  std::lock_guard lock(mutex_);
  if (!meshes_.count(mesh_id)) return false;
  std::vector<std::string> keys;
  for (const auto& [key, slot] : slots_)
    if (slot.mesh_id == mesh_id) keys.push_back(key);
  for (const auto& key : keys) remove_locked(key);
  return true;
}

size_t MeshCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}
size_t MeshCache::entries() const {
  std::lock_guard lock(mutex_);
  return lru_.size();
}
size_t MeshCache::shelved() const {
  std::lock_guard lock(mutex_);
  return shelf_lru_.size();
}
size_t MeshCache::shelf_drops() const {
  std::lock_guard lock(mutex_);
  return shelf_drops_;
}
size_t MeshCache::restores() const {
  std::lock_guard lock(mutex_);
  return restores_;
}
size_t MeshCache::meshes() const {
  std::lock_guard lock(mutex_);
  return meshes_.size();
}
size_t MeshCache::evictions() const {
  std::lock_guard lock(mutex_);
  return evictions_;
}

}  // namespace quadgrasp::server
