// What the /v1 routes do, apart from HTTP: find or make the mesh's cached preparation,
// run the work on the compute queue, and build the same JSON answers as the command line
// (api/segment_answer.h, api/plan_answer.h).
//
// A request's mesh, in order of cost:
//  1. by mesh_id, or by the digest of the bytes it was sent as before: the cache entry
//     for (mesh id, levels) is used as it is (`cached: true`);
//  2. the mesh is held but not at these levels: segment it (once, however many ask);
//  3. otherwise import it, then 2; identical bodies at the same time do both once.
// With a shared store (--store, shared_store.h), a mesh imported here is also written
// there before the answer goes out, and a mesh_id this replica does not hold is looked
// for there (after the cache, before a 404). A segmentation is taken from the store
// when another replica made it; otherwise the replica that wins the store's lock
// computes and writes it while the others wait for it (at most the lock's life, then
// they compute it themselves), so a new mesh is segmented once in the fleet.
// An unknown mesh_id is MeshNotFound (404). timing_ms has the command line's keys;
// each counts what this request spent (0 for a step the cache saved), and total runs
// from the request's first byte.
// Thread-safe: called from any number of HTTP threads.
#pragma once

#include <atomic>
#include <chrono>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "api/service_request.h"
#include "core/import/import_worker_pool.h"
#include "core/import/mesh_import.h"
#include "core/planning/scene.h"
#include "server/service/compute_queue.h"
#include "server/service/config.h"
#include "server/service/mesh_cache.h"
#include "server/service/mesh_path.h"
#include "server/service/metrics.h"
#include "server/service/shared_store.h"
#include "server/service/single_flight.h"

namespace quadgrasp::server {

// What a request did, for its log line.
struct RequestTrace {
  std::string mesh_id;
  std::optional<bool> cache_hit;
};

struct RequestClock {
  std::chrono::steady_clock::time_point start;  // the request's first byte
  Deadline deadline;
};

class Service {
 public:
  // Throws std::runtime_error if the store's password file cannot be read.
  Service(const ServeConfig& config, Metrics& metrics, SharedStore::Log store_log = {});
  Service(const Service&) = delete;  // owns the compute threads and the cache
  Service& operator=(const Service&) = delete;

  api::Json segment(const api::SegmentRequest& request, const RequestClock& clock,
                    RequestTrace& trace);
  api::Json plan(const api::PlanRequest& request, const RequestClock& clock, RequestTrace& trace);
  api::Json score(const api::ScoreRequest& request, const RequestClock& clock, RequestTrace& trace);

  // GET /v1/meshes/{id}: {mesh_id, held_in, mesh {...}, segmentations [{levels, bytes}],
  // bytes}; held_in is "memory" (this replica's cache) or "store" (only the shared store).
  api::Json mesh_status(const std::string& mesh_id);
  // DELETE /v1/meshes/{id}: from the cache and the store. Other replicas keep their
  // cached copy until it is evicted.
  void delete_mesh(const std::string& mesh_id);

  // Sampled for /metrics.
  std::vector<Gauge> gauges() const;
  // No compute slot is free: /readyz says so.
  bool saturated() const { return compute_.full(); }
  // The shared store: nullopt when there is none, else whether it answers (/readyz).
  std::optional<bool> store_reachable();

 private:
  struct Resolved {
    MeshCache::Entry entry;
    // The mesh's facts as this request's file gave them (its own reoriented and dropped
    // faces: the cached mesh may have come from another file); the mesh's, by id.
    MeshInfo info;
    bool cached = false;
    double import_ms = 0, segment_ms = 0;
    PathTiming timing(const RequestClock& clock) const {
      return {clock.start, import_ms, segment_ms};
    }
  };
  Resolved resolve(const api::MeshRef& ref, const std::vector<double>& levels,
                   const RequestClock& clock, RequestTrace& trace);
  // The cache entry for (mesh id, levels), made from `mesh` (or the held mesh, or
  // ref's payload) if it is not stored. `digest` (with *facts, updated if the payload
  // is imported here) is remembered as a source of the mesh.
  Resolved prepared(const std::string& mesh_id, const std::string& key,
                    const std::vector<double>& levels, std::shared_ptr<const ImportedMesh> mesh,
                    const api::MeshRef& ref, const std::string& digest,
                    MeshCache::SourceFacts* facts, const RequestClock& clock);
  // The entry for a mesh in hand: segmented here, or with the store's segmentation.
  std::shared_ptr<PreparedMesh> make_entry(std::shared_ptr<const ImportedMesh> mesh,
                                           const std::string& key,
                                           const std::vector<double>& levels,
                                           const RequestClock& clock);
  std::shared_ptr<PreparedMesh> segmented(std::shared_ptr<const ImportedMesh> mesh,
                                          const std::vector<double>& levels,
                                          const RequestClock& clock);
  StepRunner on_queue(const Deadline& deadline);
  std::shared_ptr<const ImportedMesh> import(const api::MeshPayload& payload, LengthUnit unit,
                                             const Deadline& deadline, double* ms = nullptr);
  Scene scene(const api::SceneRequest& request, const Deadline& deadline);
  // A mesh this replica holds, else the store's, else null.
  std::shared_ptr<const ImportedMesh> held_mesh(const std::string& mesh_id);

  ImportOptions import_options_;
  // Before compute_, so destroyed after it: the imports on its threads hold the pool's
  // workers, which die with the pool's thread.
  std::unique_ptr<ImportWorkerPool> import_pool_;
  Metrics& metrics_;
  ComputeQueue compute_;
  MeshCache cache_;
  SingleFlight<PreparedMesh> bodies_;   // by source digest and levels
  std::unique_ptr<SharedStore> store_;  // null without --store
  std::string lock_owner_;              // this replica's prefix for lock tokens
  std::atomic<uint64_t> locks_taken_{0};
};

}  // namespace quadgrasp::server
