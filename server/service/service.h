// What the /v1 routes do, apart from HTTP: find or make the mesh's cached preparation,
// run the work on the compute queue, and build the same JSON answers as the command line
// (api/segment_answer.h, api/plan_answer.h).
//
// A request's mesh, in order of cost:
//  1. by mesh_id, or by the digest of the bytes it was sent as before: the cache entry
//     for (mesh id, levels) is used as it is (`cached: true`);
//  2. the mesh is held but not at these levels: segment it (once, however many ask);
//  3. otherwise import it, then 2; identical bodies at the same time do both once.
// An unknown mesh_id is MeshNotFound (404). timing_ms has the command line's keys;
// each counts what this request spent (0 for a step the cache saved), and total runs
// from the request's first byte.
// Thread-safe: called from any number of HTTP threads.
#pragma once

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
  Service(const ServeConfig& config, Metrics& metrics);
  Service(const Service&) = delete;  // owns the compute threads and the cache
  Service& operator=(const Service&) = delete;

  api::Json segment(const api::SegmentRequest& request, const RequestClock& clock,
                    RequestTrace& trace);
  api::Json plan(const api::PlanRequest& request, const RequestClock& clock, RequestTrace& trace);
  api::Json score(const api::ScoreRequest& request, const RequestClock& clock, RequestTrace& trace);

  // GET /v1/meshes/{id}: {mesh_id, mesh {...}, segmentations [{levels, bytes}], bytes}.
  api::Json mesh_status(const std::string& mesh_id);
  // DELETE /v1/meshes/{id}.
  void delete_mesh(const std::string& mesh_id);

  // Sampled for /metrics.
  std::vector<Gauge> gauges() const;
  // No compute slot is free: /readyz says so.
  bool saturated() const { return compute_.full(); }

 private:
  struct Resolved {
    MeshCache::Entry entry;
    bool cached = false;
    double import_ms = 0, segment_ms = 0;
    PathTiming timing(const RequestClock& clock) const {
      return {clock.start, import_ms, segment_ms};
    }
  };
  Resolved resolve(const api::MeshRef& ref, const std::vector<double>& levels,
                   const RequestClock& clock, RequestTrace& trace);
  // The cache entry for (mesh id, levels), made from `mesh` (or the held mesh, or
  // ref's payload) if it is not stored.
  Resolved prepared(const std::string& mesh_id, const std::string& key,
                    const std::vector<double>& levels, std::shared_ptr<const ImportedMesh> mesh,
                    const api::MeshRef& ref, const std::string& digest, const RequestClock& clock);
  StepRunner on_queue(const Deadline& deadline);
  std::shared_ptr<const ImportedMesh> import(const api::MeshPayload& payload, LengthUnit unit,
                                             const Deadline& deadline, double* ms = nullptr);
  Scene scene(const api::SceneRequest& request, const Deadline& deadline);

  ImportOptions import_options_;
  // Before compute_, so destroyed after it: the imports on its threads hold the pool's
  // workers, which die with the pool's thread.
  std::unique_ptr<ImportWorkerPool> import_pool_;
  Metrics& metrics_;
  ComputeQueue compute_;
  MeshCache cache_;
  SingleFlight<PreparedMesh> bodies_;  // by source digest and levels
};

}  // namespace quadgrasp::server
