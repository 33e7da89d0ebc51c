// The server's cache (DESIGN §2): per mesh id and segmentation levels, the mesh, its
// segmentation and the planning context built from both (BVH, FCL model), so a plan on
// a mesh sent before skips import, segmentation and builds.
//
// Bounded by bytes: least recently used entries are evicted until the estimate of
// everything held (meshes once each, plus every entry with its plan memo) fits
// capacity_bytes. An entry larger than the whole capacity is not kept.
//
// Two tiers. Evicting an entry first shelves it: its planning context (BVHs, FCL model,
// memo: ~0.28 KB a face) is dropped, its mesh and segmentation (~50 B a
// face) stay, so the mesh id stays valid and the next request for it rebuilds only the
// planning structures from the shelved segmentation (shelved(), then prepare_mesh() with
// it: the same entry, tens of milliseconds instead of an import and a segmentation).
// The shelf keeps to a share of the capacity (shelf_capacity(): a quarter by default,
// --cache-shelf-percent; counting the meshes only shelved entries hold): beyond it after
// an eviction, or when no entry with a context is left to shelve (beyond the ones
// spared), shelved entries are dropped, least recently shelved first. An entry without
// a segmentation (a test's stand-in) is dropped, not shelved.
//
// An entry's plan memo (planner.h) grows as plans on it are remembered: charge_memo()
// after a plan charges its current size to the entry and evicts, least recently used
// first (the entry itself last), until the cache fits again. A mesh is held while at
// least one of its entries is, shelved or not. Estimates count the allocated arrays
// (vectors by capacity) and, for the FCL model, the arrays FCL allocated
// (object_collision_model_bytes); about 0.33 KB per face in all for four levels (50 B
// shelved).
//
// get_or_make() computes a missing entry once however many threads ask for it at the
// same time (single flight): the others wait and share its result or its exception.
// Source digests: a hash of the bytes a mesh was sent as (format, unit, file) maps to
// its id while the mesh is held, so the same file sent again needs no import.
//
// Entries are immutable and shared: a caller keeps its shared_ptr as long as it plans
// on it, even if the entry is evicted meanwhile. Thread-safe.
#pragma once

#include <functional>
#include <list>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <unordered_map>
#include <vector>

#include "core/common/mesh.h"
#include "core/planning/planner.h"
#include "core/segmentation/segmentation.h"
#include "server/service/single_flight.h"

namespace quadgrasp::server {

struct PreparedMesh {
  PreparedMesh() = default;
  PreparedMesh(const PreparedMesh&) = delete;  // `context` points into this one
  PreparedMesh& operator=(const PreparedMesh&) = delete;
  std::shared_ptr<const ImportedMesh> imported;
  std::vector<double> levels;                        // sorted
  std::shared_ptr<const Segmentation> segmentation;  // shared with the cache's shelf
  PlanningContext context;        // points into *imported and *segmentation: never copied or moved
  size_t bytes = 0;               // segmentation + context (the mesh is counted once per id)
  size_t segmentation_bytes = 0;  // of them, the segmentation's: what it costs shelved
  double segment_ms = 0;          // what building it took
};

// Builds the entry in place (PlanningContext holds pointers into it). With `known` (a
// segmentation another replica made at these levels, from the shared store) only the
// planning structures are built. `pool`: the segmentation's parallel steps may use its
// idle threads (the caller may be one of its jobs); the same segmentation either way.
std::shared_ptr<PreparedMesh> prepare_mesh(std::shared_ptr<const ImportedMesh> imported,
                                           const std::vector<double>& levels,
                                           const Deadline& deadline,
                                           std::shared_ptr<const Segmentation> known = nullptr,
                                           ThreadPool* pool = nullptr);

size_t estimate_bytes(const ImportedMesh& mesh);

class MeshCache {
 public:
  // shelf_percent: the share of the capacity shelved entries may hold (0 to 100).
  explicit MeshCache(size_t capacity_bytes, size_t shelf_percent = kShelfPercent)
      : capacity_(capacity_bytes),
        shelf_capacity_(capacity_bytes / 100 * shelf_percent +
                        capacity_bytes % 100 * shelf_percent / 100) {}
  MeshCache(const MeshCache&) = delete;  // one cache, one bound
  MeshCache& operator=(const MeshCache&) = delete;

  using Entry = std::shared_ptr<const PreparedMesh>;

  // The stored entry (and marks it used), or null (a shelved one too).
  Entry find(const std::string& mesh_id, const std::string& levels_key);
  // A shelved entry's mesh and segmentation, to rebuild it from.
  struct Shelved {
    std::shared_ptr<const ImportedMesh> imported;
    std::shared_ptr<const Segmentation> segmentation;
  };
  std::optional<Shelved> shelved(const std::string& mesh_id, const std::string& levels_key);
  // A held mesh (by any of its entries), or null.
  std::shared_ptr<const ImportedMesh> find_mesh(const std::string& mesh_id);
  // What one source (a body in its unit) says about its mesh that the canonical form
  // does not: two files of one mesh can differ in both (one inside out, one with
  // slivers), and each request reports its own file's.
  struct SourceFacts {
    size_t degenerate_faces_dropped = 0, duplicate_faces_dropped = 0, faces_reoriented = 0;
  };
  struct Source {
    std::string mesh_id;
    SourceFacts facts;
  };
  std::optional<Source> source(const std::string& digest);

  // Where get_or_make()'s entry came from.
  enum class Outcome { stored, made, joined };  // joined: made by a concurrent call

  // The entry, made by make() if it is not stored (make()'s exceptions propagate, to
  // every call that joined it too). `digest`, if not empty, is remembered as a source
  // of the mesh, with *facts (read after make(), which may import the source itself).
  Entry get_or_make(const std::string& mesh_id, const std::string& levels_key,
                    const std::function<std::shared_ptr<PreparedMesh>()>& make, Outcome* outcome,
                    const std::string& digest = {}, const SourceFacts* facts = nullptr);

  struct SegmentationInfo {
    std::vector<double> levels;
    size_t bytes = 0;      // the entry's, with its plan memo's
    bool shelved = false;  // the segmentation alone, its planning structures dropped
  };
  struct MeshInfo {
    std::shared_ptr<const ImportedMesh> imported;
    size_t mesh_bytes = 0;
    std::vector<SegmentationInfo> segmentations;  // most recently used first
  };
  std::optional<MeshInfo> describe(const std::string& mesh_id);

  // Re-reads the size of the entry's plan memo (plan_memo_bytes()) and charges it to
  // the entry, evicting to stay within capacity. Nothing for an entry not held.
  void charge_memo(const Entry& entry);

  // Drops the mesh and all its entries, shelved ones too; false if it was not held.
  bool erase(const std::string& mesh_id);

  size_t capacity() const { return capacity_; }
  size_t shelf_capacity() const { return shelf_capacity_; }
  size_t bytes() const;
  size_t entries() const;  // with a planning context
  size_t shelved() const;  // on the shelf
  size_t meshes() const;
  size_t evictions() const;    // planning contexts dropped (shelved or not) since start
  size_t shelf_drops() const;  // shelved entries dropped since start
  size_t restores() const;     // shelved entries made whole again since start
  // The shelf's share of the capacity: beyond it, shelved entries are dropped first
  // (least recently shelved first), so that a working set of whole entries is not
  // shelved to keep meshes nobody asks for.
  static constexpr size_t kShelfPercent = 25;  // the default share of the shelf

 private:
  struct Slot {
    Entry entry;                                // null while shelved
    std::shared_ptr<const Segmentation> shelf;  // while shelved
    std::vector<double> levels;                 // while shelved
    std::string mesh_id;
    std::list<std::string>::iterator lru;  // into lru_, or shelf_lru_ while shelved
    size_t memo_bytes = 0;                 // charged by charge_memo(), part of bytes_
    size_t shelf_bytes = 0;                // while shelved, part of bytes_
    size_t bytes() const { return entry ? entry->bytes + memo_bytes : shelf_bytes; }
  };
  struct MeshRecord {
    std::shared_ptr<const ImportedMesh> imported;
    size_t bytes = 0;
    size_t entries = 0;  // slots, shelved ones too
    size_t whole = 0;    // slots with a context: with none, the mesh is the shelf's
    std::vector<std::string> digests;
  };

  void insert_locked(const std::string& key, const Entry& entry, const std::string& digest,
                     const SourceFacts& facts);
  void remove_locked(const std::string& key);
  void remember_locked(MeshRecord& record, const std::string& digest, const std::string& mesh_id,
                       const SourceFacts& facts);
  void evict_to_fit_locked(size_t keep);       // keep: entries spared, most recent first
  bool shelve_locked(const std::string& key);  // false: nothing to shelve it as
  // A slot of the mesh got (+1) or lost (−1) its context: the mesh's bytes move between
  // the tiers when its last whole slot goes or its first comes.
  void count_whole_locked(MeshRecord& mesh, int change);

  const size_t capacity_;
  const size_t shelf_capacity_;  // shelved entries may hold this much of it
  mutable std::mutex mutex_;
  std::list<std::string> lru_;        // keys with a context, most recently used first
  std::list<std::string> shelf_lru_;  // shelved keys, most recently shelved first
  std::unordered_map<std::string, Slot> slots_;
  std::unordered_map<std::string, MeshRecord> meshes_;
  std::unordered_map<std::string, Source> sources_;  // by digest
  // shelf_bytes_: the shelved slots and the meshes only they hold.
  size_t bytes_ = 0, shelf_bytes_ = 0, evictions_ = 0, shelf_drops_ = 0, restores_ = 0;
  SingleFlight<PreparedMesh> flight_;
};

}  // namespace quadgrasp::server
