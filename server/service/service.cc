#include "server/service/service.h"

#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <thread>

#include "api/plan_answer.h"
#include "api/pressure_json.h"
#include "api/request_json.h"
#include "api/segment_answer.h"
#include "api/warnings.h"
#include "core/common/errors.h"
#include "core/common/sha256.h"
#include "core/import/import_worker_client.h"
#include "core/planning/planner.h"
#include "server/service/problem.h"

namespace quadgrasp::server {
namespace {

using Clock = std::chrono::steady_clock;

MeshCache::SourceFacts source_facts(const MeshInfo& info) {
  return {info.degenerate_faces_dropped, info.duplicate_faces_dropped, info.faces_reoriented};
}

// SHA-256 of what a mesh was sent as: its kind, format and unit, then its bytes.
std::string source_digest(const api::MeshPayload& payload, LengthUnit unit) {
  Sha256 sha;
  auto feed = [&](const void* p, size_t n) { sha.update(p, n); };
  const std::string unit_name(to_string(unit));
  if (const auto* file = std::get_if<api::MeshFile>(&payload)) {
    const std::string head =
        "file\n" + std::string(to_string(file->format)) + "\n" + unit_name + "\n";
    feed(head.data(), head.size());
    feed(file->bytes.data(), file->bytes.size());
  } else {
    const auto& arrays = std::get<api::MeshArrays>(payload);
    const std::string head =
        "arrays\n" + unit_name + "\n" + std::to_string(arrays.vertices.size()) + "\n";
    feed(head.data(), head.size());
    feed(arrays.vertices.data(), arrays.vertices.size() * sizeof(Eigen::Vector3d));
    feed(arrays.faces.data(), arrays.faces.size() * sizeof(Face));
  }
  return sha.hex();
}

// The unit this request read its mesh in; empty (the cached mesh's) for a mesh_id.
std::string_view request_unit(const api::MeshRef& ref) {
  return ref.payload ? to_string(ref.unit) : std::string_view();
}

std::string first_line_of(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  if (!in || !std::getline(in, line))
    throw std::runtime_error("--store-password-file: cannot read '" + path + "'");
  if (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

}  // namespace

Service::Service(const ServeConfig& config, Metrics& metrics, SharedStore::Log store_log)
    : metrics_(metrics),
      compute_(config.workers, config.queue),
      cache_(config.cache_bytes, config.cache_shelf_percent) {
  import_options_.limits.max_faces = config.max_faces;
  import_options_.limits.max_vertices = config.max_faces;
  import_options_.limits.max_input_bytes = config.max_body_bytes;
  // Every mesh file is parsed by the worker: without it the server would start and then
  // answer every file with a 500. A broken installation is said at start-up instead.
  const std::string worker = find_import_worker(import_options_.worker_path);
  if (::access(worker.c_str(), X_OK) != 0)
    throw std::runtime_error("cannot run the import worker " + worker + " (" +
                             std::strerror(errno) + "): " + import_worker::kMissingWorkerCure);
  if (config.import_pool > 0) {
    import_pool_ = std::make_unique<ImportWorkerPool>(config.import_pool, import_options_);
    import_options_.worker_pool = import_pool_.get();
  }
  if (config.store_address) {  // validate() parsed --store
    StoreSettings settings;
    settings.redis.address = *config.store_address;
    if (!config.store_password_file.empty())
      settings.redis.password = first_line_of(config.store_password_file);
    settings.redis.connect_timeout_seconds = config.store_connect_timeout_seconds;
    settings.redis.timeout_seconds = config.store_timeout_seconds;
    settings.ttl_seconds = config.store_ttl_seconds;
    settings.limits = import_options_.limits;
    store_ = std::make_unique<SharedStore>(std::move(settings), metrics, std::move(store_log));
    std::random_device random;
    lock_owner_ = config.replica_name + "/" + std::to_string(::getpid()) + "/" +
                  std::to_string(random()) + std::to_string(random());
  }
}

std::shared_ptr<PreparedMesh> Service::segmented(std::shared_ptr<const ImportedMesh> mesh,
                                                 const std::vector<double>& levels,
                                                 const RequestClock& clock) {
  auto made = segment_step(std::move(mesh), levels, clock.deadline, on_queue(clock.deadline),
                           nullptr, nullptr, &compute_.pool());
  metrics_.count_segmentation();
  return made;
}

std::shared_ptr<PreparedMesh> Service::make_entry(std::shared_ptr<const ImportedMesh> mesh,
                                                  const std::string& key,
                                                  const std::vector<double>& levels,
                                                  const RequestClock& clock) {
  if (!store_) return segmented(std::move(mesh), levels, clock);
  auto from_store = [&](Segmentation s) {
    return segment_step(mesh, levels, clock.deadline, on_queue(clock.deadline), nullptr,
                        std::make_shared<const Segmentation>(std::move(s)));
  };
  if (auto stored = store_->get_segmentation(*mesh, key, levels))
    return from_store(std::move(*stored));
  // The lock lives as long as a slow segmentation might (a replica that dies holding it
  // delays the others by this much at most); the waiters poll for the value meanwhile.
  constexpr auto kLockLife = std::chrono::seconds(10);
  constexpr auto kPoll = std::chrono::milliseconds(10);
  const std::string token = lock_owner_ + "/" + std::to_string(locks_taken_.fetch_add(1));
  const std::string& id = mesh->info.mesh_id;
  const int64_t life_ms = std::chrono::milliseconds(kLockLife).count();
  auto lock = store_->lock_segmentation(id, key, token, life_ms);
  const auto give_up = std::chrono::steady_clock::now() + kLockLife;
  while (lock == SharedStore::Lock::busy && std::chrono::steady_clock::now() < give_up &&
         !clock.deadline.expired()) {
    std::this_thread::sleep_for(kPoll);
    if (auto stored = store_->get_segmentation(*mesh, key, levels))
      return from_store(std::move(*stored));
    lock = store_->lock_segmentation(id, key, token, life_ms);  // free again: its holder failed
  }
  std::shared_ptr<PreparedMesh> made;
  try {
    made = segmented(mesh, levels, clock);
  } catch (...) {  // past the deadline, say: the others need not wait out the lock
    if (lock == SharedStore::Lock::held) store_->unlock_segmentation(id, key, token);
    throw;
  }
  store_->put_segmentation(*made->segmentation, *mesh, key);
  if (lock == SharedStore::Lock::held) store_->unlock_segmentation(id, key, token);
  return made;
}

std::shared_ptr<const ImportedMesh> Service::held_mesh(const std::string& mesh_id) {
  auto mesh = cache_.find_mesh(mesh_id);
  if (!mesh && store_) mesh = store_->get_mesh(mesh_id);
  return mesh;
}

std::optional<bool> Service::store_reachable() {
  if (!store_) return std::nullopt;
  return store_->reachable();
}

StepRunner Service::on_queue(const Deadline& deadline) {
  return [this, deadline](const std::function<void()>& step) { compute_.run(step, deadline); };
}

std::shared_ptr<const ImportedMesh> Service::import(const api::MeshPayload& payload,
                                                    LengthUnit unit, const Deadline& deadline,
                                                    double* ms) {
  auto imported = import_step(payload, unit, import_options_, on_queue(deadline), ms);
  metrics_.count_import();
  return imported;
}

Service::Resolved Service::prepared(const std::string& mesh_id, const std::string& key,
                                    const std::vector<double>& levels,
                                    std::shared_ptr<const ImportedMesh> mesh,
                                    const api::MeshRef& ref, const std::string& digest,
                                    MeshCache::SourceFacts* facts, const RequestClock& clock) {
  Resolved r;
  const auto start = Clock::now();
  MeshCache::Outcome outcome = MeshCache::Outcome::stored;
  r.entry = cache_.get_or_make(
      mesh_id, key,
      [&] {
        // Shelved (evicted, its segmentation kept): only the planning structures again.
        if (auto shelf = cache_.shelved(mesh_id, key))
          return segment_step(shelf->imported, levels, clock.deadline, on_queue(clock.deadline),
                              nullptr, shelf->segmentation);
        // No mesh in hand: asked for by id, or the entry found earlier was evicted meanwhile.
        if (!mesh) mesh = cache_.find_mesh(mesh_id);
        if (!mesh && ref.payload) {
          mesh = import(*ref.payload, ref.unit, clock.deadline);
          if (facts) *facts = source_facts(mesh->info);
        }
        if (!mesh && store_) mesh = store_->get_mesh(mesh_id);  // another replica's
        if (!mesh) throw MeshNotFound(mesh_id);
        return make_entry(mesh, key, levels, clock);
      },
      &outcome, digest, facts);
  r.cached = outcome == MeshCache::Outcome::stored;
  r.segment_ms = r.cached ? 0 : ms_since(start);
  return r;
}

Service::Resolved Service::resolve(const api::MeshRef& ref, const std::vector<double>& levels,
                                   const RequestClock& clock, RequestTrace& trace) {
  const std::string key = api::levels_key(levels);
  Resolved r;
  std::optional<MeshCache::SourceFacts> facts;  // this request's file's, once known
  if (ref.mesh_id) {
    trace.mesh_id = *ref.mesh_id;
    r = prepared(*ref.mesh_id, key, levels, nullptr, ref, {}, nullptr, clock);
  } else {
    const std::string digest = source_digest(*ref.payload, ref.unit);
    if (auto known = cache_.source(digest)) {  // sent before: no import
      facts = known->facts;
      if (cache_.find(known->mesh_id, key)) {
        r = prepared(known->mesh_id, key, levels, nullptr, ref, digest, &*facts, clock);
      } else if (auto mesh = cache_.find_mesh(known->mesh_id)) {
        r = prepared(known->mesh_id, key, levels, mesh, ref, digest, &*facts, clock);
      }
    }
    if (!r.entry) {
      // Identical bodies at the same time import and segment once: the first does
      // both, the others wait for its entry.
      Resolved lead;
      bool leader = false;
      const auto start = Clock::now();
      auto entry = bodies_.run(
          digest + "|" + key,
          [&] {
            double import_ms = 0;
            auto mesh = import(*ref.payload, ref.unit, clock.deadline, &import_ms);
            if (store_) store_->put_mesh(*mesh);  // before the answer: any replica can use the id
            facts = source_facts(mesh->info);
            lead = prepared(mesh->info.mesh_id, key, levels, mesh, ref, digest, &*facts, clock);
            lead.import_ms = import_ms;
            return lead.entry;
          },
          &leader);
      if (leader) {
        r = lead;
      } else {  // the same body as the leader's: its facts
        r.entry = entry;
        r.segment_ms = ms_since(start);
        if (auto known = cache_.source(digest)) facts = known->facts;
      }
    }
    trace.mesh_id = r.entry->imported->info.mesh_id;
  }
  r.info = r.entry->imported->info;
  if (facts) {
    r.info.degenerate_faces_dropped = facts->degenerate_faces_dropped;
    r.info.duplicate_faces_dropped = facts->duplicate_faces_dropped;
    r.info.faces_reoriented = facts->faces_reoriented;
  }
  trace.cache_hit = r.cached;
  if (r.cached)
    metrics_.count_cache_hit();
  else
    metrics_.count_cache_miss();
  return r;
}

// The service's side of api::resolve_scene(): ids from the cache, inline meshes
// imported on the compute queue.
Scene Service::scene(const api::SceneRequest& request, const Deadline& deadline) {
  api::ObstacleMeshSource source;
  source.find = [this](const std::string& mesh_id, size_t) {
    auto held = held_mesh(mesh_id);
    if (!held) throw MeshNotFound(mesh_id);
    return held;
  };
  source.import = [&](const api::MeshPayload& mesh) {
    return import(mesh, LengthUnit::m, deadline);  // obstacle meshes are in metres
  };
  return api::resolve_scene(request, source);
}

api::Json Service::segment(const api::SegmentRequest& request, const RequestClock& clock,
                           RequestTrace& trace) {
  const Resolved r = resolve(request.mesh, request.levels, clock, trace);
  const api::Json timing = timing_json(r.timing(clock));
  // The cached mesh remembers the unit it was first sent in; this request's is the one to report.
  const std::string unit = request.mesh.payload ? std::string(to_string(request.mesh.unit)) : "";
  api::Json answer =
      api::segment_answer(*r.entry->imported, *r.entry->segmentation, r.cached,
                          {request.face_ids, request.geometry, unit, &r.info}, timing);
  answer["timing_ms"]["total"] = ms_since(clock.start);
  return answer;
}

api::Json Service::plan(const api::PlanRequest& request, const RequestClock& clock,
                        RequestTrace& trace) {
  PlanOptions options;
  options.gripper = request.gripper;
  options.max_grasps = request.max_grasps;
  options.contact_model = request.contact_model;
  options.allow_non_force_closure = request.allow_non_force_closure;
  options.deadline = clock.deadline;
  options.scene = scene(request.scene, clock.deadline);
  const Resolved r = resolve(request.mesh, request.levels, clock, trace);
  const PlanningContext& context = r.entry->context;
  const api::Figures figures =
      api::resolve_figures(request.figures, *context.mesh, context.mass, options.scene);
  options.figures = figures.options();
  options.rank_by = request.ranking.rank_by;
  options.min_separation = request.ranking.min_separation;
  const auto start = Clock::now();
  const PlanResult result = compute_.run(
      [&] { return quadgrasp::plan(r.entry->context, options, &compute_.pool()); }, clock.deadline);
  cache_.charge_memo(r.entry);  // the plan may have been memoised: the cache counts it
  const api::Json timing = timing_json(r.timing(clock), "plan", ms_since(start));
  const ImportedMesh& imported = *r.entry->imported;
  const auto warnings = api::answer_warnings({.info = &r.info,
                                              .unit = request_unit(request.mesh),
                                              .mesh = &imported.mesh,
                                              .scene = &options.scene,
                                              .gripper = &options.gripper,
                                              .segmentation = r.entry->segmentation.get(),
                                              .plan = &result,
                                              .figures = &figures});
  api::Json answer =
      api::plan_answer(imported.info.mesh_id, r.cached, options.gripper, result, options.scene.X_WO,
                       timing, warnings, figures, request.ranking);
  if (request.pressure)
    compute_.run(
        [&] {
          api::put_plan_pressure(answer, context, result.grasps, options.gripper, &compute_.pool());
          return 0;
        },
        clock.deadline);
  return answer;
}

api::Json Service::score(const api::ScoreRequest& request, const RequestClock& clock,
                         RequestTrace& trace) {
  Scene scene_W = scene(request.scene, clock.deadline);
  const Resolved r = resolve(request.mesh, request.levels, clock, trace);
  const auto& source = request.grasp.source;
  if (source) api::check_source(*source, *r.entry->segmentation);
  const PlanningContext& context = r.entry->context;
  const api::Figures figures =
      api::resolve_figures(request.figures, *context.mesh, context.mass, scene_W);
  const auto start = Clock::now();
  const ScoreResult result = compute_.run(
      [&] {
        return quadgrasp::score(context, request.grasp.X_OG, source, request.gripper,
                                request.contact_model, scene_W, figures.options());
      },
      clock.deadline);
  const api::Json timing = timing_json(r.timing(clock), "score", ms_since(start));
  const ImportedMesh& imported = *r.entry->imported;
  const auto warnings = api::answer_warnings({.info = &r.info,
                                              .unit = request_unit(request.mesh),
                                              .mesh = &imported.mesh,
                                              .scene = &scene_W,
                                              .gripper = &request.gripper,
                                              .score = &result,
                                              .figures = &figures});
  api::Json answer = api::score_answer(imported.info.mesh_id, r.cached, request.gripper, result,
                                       scene_W.X_WO, timing, warnings, figures);
  if (request.pressure)
    compute_.run(
        [&] {
          api::put_score_pressure(answer, context, result.grasp,
                                  result.reject == RejectReason::none, request.gripper);
          return 0;
        },
        clock.deadline);
  return answer;
}

api::Json Service::mesh_status(const std::string& mesh_id) {
  auto info = cache_.describe(mesh_id);
  const bool in_memory = bool(info);
  if (!info)
    if (auto stored = store_ ? store_->get_mesh(mesh_id) : nullptr)
      info = MeshCache::MeshInfo{stored, 0, {}};
  if (!info) throw MeshNotFound(mesh_id);
  const ImportedMesh& m = *info->imported;
  api::Json segmentations = api::Json::array();
  size_t bytes = info->mesh_bytes;
  for (const auto& s : info->segmentations) {
    segmentations.push_back({{"levels", s.levels}, {"bytes", s.bytes}, {"shelved", s.shelved}});
    bytes += s.bytes;
  }
  return {{"mesh_id", mesh_id},
          {"held_in", in_memory ? "memory" : "store"},
          {"mesh",
           {{"vertices", m.mesh.vertices.size()},
            {"faces", m.mesh.faces.size()},
            {"unit", m.info.unit},
            {"bbox_min", api::to_json(m.info.bbox_min)},
            {"bbox_max", api::to_json(m.info.bbox_max)},
            {"degenerate_faces_dropped", m.info.degenerate_faces_dropped},
            {"duplicate_faces_dropped", m.info.duplicate_faces_dropped}}},
          {"segmentations", segmentations},
          {"bytes", bytes}};
}

void Service::delete_mesh(const std::string& mesh_id) {
  const bool held = cache_.erase(mesh_id);
  const bool stored = store_ && store_->erase_mesh(mesh_id);
  if (!held && !stored) throw MeshNotFound(mesh_id);
}

std::vector<Gauge> Service::gauges() const {
  return {
      {"quadgrasp_cache_bytes", "Estimated bytes held by the mesh cache", double(cache_.bytes())},
      {"quadgrasp_cache_capacity_bytes", "The cache's bound (--cache-bytes)",
       double(cache_.capacity())},
      {"quadgrasp_cache_entries",
       "Cached segmentations (mesh id and levels) with their planning structures",
       double(cache_.entries())},
      {"quadgrasp_cache_shelved",
       "Cached segmentations without planning structures (evicted, rebuilt when asked for)",
       double(cache_.shelved())},
      {"quadgrasp_cache_meshes", "Cached meshes", double(cache_.meshes())},
      {"quadgrasp_cache_evictions",
       "Entries whose planning structures were evicted to stay under the bound, since start",
       double(cache_.evictions())},
      {"quadgrasp_cache_shelf_drops",
       "Shelved entries dropped to stay under the bound, since start",
       double(cache_.shelf_drops())},
      {"quadgrasp_cache_restores",
       "Shelved entries whose planning structures were rebuilt, since start",
       double(cache_.restores())},
      {"quadgrasp_face_moments_bytes",
       "Face moments kept for the mesh planned last, for its next plan (outside the cache's "
       "bound)",
       double(kept_face_moments_bytes())},
      {"quadgrasp_queue_depth", "Compute jobs waiting for a worker", double(compute_.waiting())},
      {"quadgrasp_queue_capacity", "Compute jobs that may wait (--queue)",
       double(compute_.capacity())},
      {"quadgrasp_jobs_running", "Compute jobs running", double(compute_.running())},
      {"quadgrasp_workers", "Compute worker threads (--workers)", double(compute_.workers())},
      {"quadgrasp_import_workers_idle",
       "Import worker processes started ahead and waiting for a mesh (--import-pool)",
       double(import_pool_ ? import_pool_->idle() : 0)},
      {"quadgrasp_store_configured", "1 if a shared store is configured (--store)",
       store_ ? 1.0 : 0.0},
      {"quadgrasp_store_up", "1 if the shared store's last call succeeded",
       store_ && store_->up() ? 1.0 : 0.0}};
}

}  // namespace quadgrasp::server
