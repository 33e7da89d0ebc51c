#include "core/planning/planner.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <future>
#include <mutex>
#include <string>

#include "core/planning/evaluation_cache.h"
#include "core/planning/grasp_figures.h"
#include "core/planning/ranking.h"

namespace quadgrasp {

struct PlanMemo {
  static constexpr size_t kEntries = 32;
  std::mutex mutex;
  std::deque<std::pair<std::string, PlanResult>> entries;  // oldest first
  size_t bytes = sizeof(PlanMemo);                         // of all the entries, see entry_bytes()
  // The faces' moments, while this mesh is the one planned last (kept_face_moments()).
  std::shared_ptr<const FaceMoments> moments;
};

namespace {

// What one memoised plan holds: its key, its grasps (with their sources' cluster
// lists) and its stats' maps, counted by capacity, plus the deque's share of a slot.
size_t entry_bytes(const std::string& key, const PlanResult& r) {
  constexpr size_t kMapNode = 4 * sizeof(void*);  // a std::map node's links and colour
  size_t bytes =
      sizeof(std::pair<std::string, PlanResult>) + key.capacity() +
      r.grasps.capacity() * sizeof(Grasp) +
      r.stats.rejected.size() * (kMapNode + sizeof(std::pair<const RejectReason, size_t>));
  for (const Grasp& g : r.grasps)
    if (g.source) bytes += g.source->clusters.capacity() * sizeof(g.source->clusters[0]);
  return bytes;
}

// The face moments a plan's refits read. A context with a memo keeps them for its next
// plan while it is the one planned last in the process; a plan on another releases
// them (plans still running on it keep theirs until they end). So beyond the running
// plans' own, the moments of one mesh are kept: 328 B a face, at most kKeptMomentsBytes.
// They are kept in the context's face_order (the ray BVH's leaf order).
// keep false (plan_uncached()): new ones, kept by nobody.
constexpr size_t kKeptMomentsBytes = size_t(64) << 20;
struct LastPlanned {
  std::mutex mutex;
  std::weak_ptr<PlanMemo> memo;  // the context planned last
};
LastPlanned& last_planned() {
  static LastPlanned last;
  return last;
}
std::shared_ptr<const FaceMoments> plan_moments(const PlanningContext& c, bool keep) {
  const size_t bytes = c.mesh->faces.size() * sizeof(FaceMoments::Figures);
  if (!keep || !c.memo || bytes > kKeptMomentsBytes)
    return std::make_shared<FaceMoments>(*c.mesh, c.refit, c.face_order);
  std::weak_ptr<PlanMemo>& last = last_planned().memo;
  std::lock_guard lock(last_planned().mutex);
  const std::shared_ptr<PlanMemo> previous = last.lock();
  if (previous != c.memo) {
    if (previous) {
      std::lock_guard memo_lock(previous->mutex);
      previous->moments.reset();
    }
    last = c.memo;
  }
  std::lock_guard memo_lock(c.memo->mutex);
  if (!c.memo->moments)
    c.memo->moments = std::make_shared<FaceMoments>(*c.mesh, c.refit, c.face_order);
  return c.memo->moments;
}

}  // namespace

size_t kept_face_moments(const PlanningContext& c) {
  if (!c.memo) return 0;
  std::lock_guard lock(c.memo->mutex);
  return c.memo->moments ? c.memo->moments->kept() : 0;
}

size_t kept_face_moments_bytes() {
  std::lock_guard lock(last_planned().mutex);
  const std::shared_ptr<PlanMemo> memo = last_planned().memo.lock();
  if (!memo) return 0;
  std::lock_guard memo_lock(memo->mutex);
  return memo->moments ? memo->moments->bytes() : 0;
}

std::string_view to_string(RankBy rank_by) {
  switch (rank_by) {
    case RankBy::stability_index:
      return "stability_index";
    case RankBy::robust_index:
      return "robust_index";
    case RankBy::required_grip_force:
      return "required_grip_force";
    case RankBy::epsilon:
      return "epsilon";
  }
  return "?";
}

PlanningContext make_mesh_structures(const Mesh& mesh, StructureThreads threads) {
  PlanningContext c;
  c.mesh = &mesh;
  // FCL's tree is most of the cost (~45 of ~60 ms for 19k faces): with two threads,
  // built on one of its own while this one builds the rest. The future's destructor
  // joins if one throws.
  std::future<std::shared_ptr<const ObjectCollisionModel>> collision;
  if (threads == StructureThreads::two)
    collision =
        std::async(std::launch::async, [&mesh] { return make_object_collision_model(mesh); });
  c.mesh_surface = make_mesh_ray_surface(mesh);
  c.face_order = FaceOrder::of(c.mesh_surface.bvh, mesh.faces.size());  // ~50 µs for 19k
  c.refit = refit_frame(mesh);
  c.mass = mass_properties(mesh);
  c.collision = collision.valid() ? collision.get() : make_object_collision_model(mesh);
  c.memo = std::make_shared<PlanMemo>();
  return c;
}

void attach_segmentation(PlanningContext& c, const Segmentation& segmentation) {
  c.segmentation = &segmentation;
  c.evaluations = std::make_shared<EvaluationCache>();
  c.cluster_of_face.clear();
  for (const auto& level : segmentation.levels) {
    std::vector<int32_t> of_face(c.mesh->faces.size(), -1);
    for (const auto& cluster : level.clusters)
      for (int32_t f : cluster.faces) of_face[f] = cluster.id;
    c.cluster_of_face.push_back(std::move(of_face));
  }
}

PlanningContext make_planning_context(const Mesh& mesh, const Segmentation& segmentation) {
  PlanningContext c = make_mesh_structures(mesh);
  attach_segmentation(c, segmentation);
  return c;
}

namespace {

// What a candidate is checked against besides its own surfaces.
struct Checker {
  const PlanningContext& context;
  const SceneCollisionModel* scene;
  Eigen::Isometry3d X_WO;
  const GripperParams& gripper;
  EvaluationCache* cache;  // null: every contact and collision computed

  // The pads' stress models are named on the mesh model only: a plan returns mesh-model
  // contacts (the quadric model's seeds and refinement only rank).
  GraspEvaluation contact(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s) const {
    PadSampling sampling;
    sampling.name_stress_model = s.model == ContactModelKind::mesh;
    return evaluate_contact(context, cache, X_OG, s, gripper, sampling);
  }

  // check_collisions(), with the object's half through the cache when there is one.
  RejectReason collisions(const GraspEvaluation& e) const {
    const ObjectCollisionModel& object = *context.collision;
    const TriangleBvh& bvh = context.mesh_surface.bvh;
    if (!cache) return check_collisions(object, bvh, scene, X_WO, e.X_OG, e.width_m, gripper);
    if (meets_obstacle(scene, X_WO, e.X_OG, e.width_m, gripper)) return RejectReason::obstacle;
    const bool hit = cache->object_collision(e.X_OG, e.width_m, gripper, [&] {
      return meets_object(object, bvh, e.X_OG, e.width_m, gripper);
    });
    return hit ? RejectReason::collision : RejectReason::none;
  }

  // Contact, then collision: the cheap rejections first.
  GraspEvaluation evaluate(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s) const {
    GraspEvaluation e = contact(X_OG, s);
    if (e.reject == RejectReason::none) e.reject = collisions(e);
    return e;
  }

  // The seed, backed off along −z_G while the palm or finger roots hit something: steps
  // of a quarter pad length up to one pad length, then halving back towards the last
  // blocked offset to keep the pads as deep as the gripper allows. A seed is the seed
  // at 0 (and its reason) unless some step is free; when the palm blocks every step
  // whatever the contact there (palm_blocks_every_width()), none is, and no step's
  // contact is computed: the same answer for 4 contacts and collisions less. 16 of the 22
  // blocked seeds of BM_PlanNewQuestion's bottle; a plan on a table, by instructions:
  // the shipped 10k-face bottle −15 %, the 19k-face one −7 %.
  GraspEvaluation seed(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s) const {
    auto backed_pose = [&](double d) {
      Eigen::Isometry3d X = X_OG;
      X.translation() -= d * X_OG.linear().col(2);
      return X;
    };
    auto backed = [&](double d) { return evaluate(backed_pose(d), s); };
    GraspEvaluation e = backed(0);
    if (e.reject != RejectReason::collision && e.reject != RejectReason::obstacle) return e;
    const double step = gripper.pad_length / 4;
    const auto palm_blocks = [&](double d) {
      return palm_blocks_every_width(*context.collision, scene, X_WO, backed_pose(d), gripper);
    };
    bool every_step_blocked = true;
    for (double d = step; d <= gripper.pad_length + 1e-9 && every_step_blocked; d += step)
      every_step_blocked = palm_blocks(d);
    if (every_step_blocked) return e;
    double blocked = 0;
    for (double d = step; d <= gripper.pad_length + 1e-9; d += step) {
      GraspEvaluation next = backed(d);
      if (next.reject == RejectReason::collision || next.reject == RejectReason::obstacle) {
        blocked = d;
        continue;
      }
      if (next.reject != RejectReason::none) return e;  // backed off the target: keep the reason
      double free = d;
      for (int i = 0; i < 2; ++i) {
        const double mid = (blocked + free) / 2;
        GraspEvaluation m = backed(mid);
        if (m.reject == RejectReason::none)
          free = mid, next = m;
        else
          blocked = mid;
      }
      return next;
    }
    return e;
  }

  // Slide along y_G to maximise the index: a coarse pass over ±w/2, then ±w/8 around
  // the best. Keeps the seed when nothing collision-free beats it. The collision check
  // runs only for a pose whose contact would beat the best so far (the same answer as
  // checking every pose, for less).
  GraspEvaluation refine(const GraspEvaluation& seed, const GraspSurfaces& s) const {
    GraspEvaluation best = seed;
    auto try_offset = [&](const Eigen::Isometry3d& from, double dy) {
      Eigen::Isometry3d X = from;
      X.translation() += dy * from.linear().col(1);
      GraspEvaluation e = contact(X, s);
      if (e.reject != RejectReason::none || !(e.stability_index > best.stability_index)) return;
      e.reject = collisions(e);
      if (e.reject == RejectReason::none) best = e;
    };
    const Eigen::Isometry3d origin = seed.X_OG;
    const double w = gripper.pad_width;
    for (double dy : {-w / 2, -w / 4, w / 4, w / 2}) try_offset(origin, dy);
    const Eigen::Isometry3d center = best.X_OG;
    for (double dy : {-w / 8, w / 8}) try_offset(center, dy);
    return best;
  }
};

// The steps of plan_uncached(), in the order it takes them.

// Every candidate's seed (contact, then collision, backed off where blocked) and the
// surfaces it is judged on; the survivors, in candidate order; the others counted.
struct Seeds {
  std::vector<GraspEvaluation> evaluations;
  std::vector<GraspSurfaces> surfaces;
  std::vector<size_t> alive;
};
Seeds seed_candidates(const PlanningContext& c, const CandidateSet& set, const PlanOptions& options,
                      const FaceMoments& moments, const Checker& checker, ThreadPool* pool,
                      PlanStats& stats) {
  const size_t n = set.candidates.size();
  Seeds seeds{std::vector<GraspEvaluation>(n), std::vector<GraspSurfaces>(n), {}};
  const std::vector<size_t> order =
      canonical_first(n, [&](size_t i) { return set.candidates[i].X_OG; });
  parallel_for(pool, n, [&](size_t q) {
    if ((q & 15) == 0) options.deadline.check();
    const size_t i = order[q];
    seeds.surfaces[i] = surfaces_for(c, set.candidates[i].source, options.contact_model, &moments);
    seeds.evaluations[i] = checker.seed(set.candidates[i].X_OG, seeds.surfaces[i]);
  });
  for (size_t i = 0; i < n; ++i) {
    const GraspEvaluation& e = seeds.evaluations[i];
    if (e.reject == RejectReason::none)
      seeds.alive.push_back(i);
    else
      ++stats.rejected[e.reject];
    if (too_thin(e)) ++stats.too_thin, stats.thinnest_m = std::min(stats.thinnest_m, e.width_m);
  }
  return seeds;
}

// The one ranking: by refined index, ties by candidate index (refined is in candidate
// order), so equal scores keep their order across runs and worker counts. Repeats
// (refinement can bring two seeds to one pose) are dropped over the whole ranking: a
// pose is a repeat of a better one, whatever max_grasps is. Indices into refined.
std::vector<size_t> distinct_ranking(const std::vector<GraspEvaluation>& refined,
                                     PlanStats& stats) {
  std::vector<size_t> order(refined.size());
  for (size_t j = 0; j < order.size(); ++j) order[j] = j;
  std::stable_sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return refined[a].stability_index > refined[b].stability_index;
  });
  std::vector<size_t> distinct;
  for (size_t j : order) {
    const bool repeat = std::any_of(distinct.begin(), distinct.end(), [&](size_t kept) {
      return same_grasp_pose(refined[kept].X_OG, refined[j].X_OG);
    });
    if (repeat)
      ++stats.duplicates;
    else
      distinct.push_back(j);
  }
  return distinct;
}

// Every distinct refined survivor on the final model: the mesh contact model at its
// refined pose (and the collision filter again, at the re-centred pose), in parallel;
// with contact_model mesh, the refined evaluation itself. Those it rejects are counted.
std::vector<RankEntry> final_entries(const PlanningContext& c, const CandidateSet& set,
                                     const PlanOptions& options, const Checker& checker,
                                     const std::vector<size_t>& alive,
                                     const std::vector<GraspEvaluation>& refined,
                                     const std::vector<size_t>& distinct, ThreadPool* pool,
                                     PlanStats& stats) {
  std::vector<GraspEvaluation> on_mesh(distinct.size());
  const std::vector<size_t> order =
      canonical_first(distinct.size(), [&](size_t d) { return refined[distinct[d]].X_OG; });
  parallel_for(pool, distinct.size(), [&](size_t q) {
    if ((q & 15) == 0) options.deadline.check();
    const size_t d = order[q], j = distinct[d];
    on_mesh[d] =
        options.contact_model == ContactModelKind::mesh
            ? refined[j]
            : checker.evaluate(refined[j].X_OG, surfaces_for(c, set.candidates[alive[j]].source,
                                                             ContactModelKind::mesh));
  });
  std::vector<RankEntry> entries;
  for (size_t d = 0; d < distinct.size(); ++d) {
    if (on_mesh[d].reject != RejectReason::none) {
      ++stats.rejected[on_mesh[d].reject];
      continue;
    }
    const size_t candidate = alive[distinct[d]];
    entries.push_back({to_grasp(on_mesh[d], set.candidates[candidate].source), candidate});
  }
  return entries;
}

// The kept grasps with every figure: what the pads hold, the grip force, the robust
// figures (for those the ranking did not need them for), in parallel.
std::vector<Grasp> complete_kept(const PlanningContext& c, const PlanOptions& options,
                                 std::vector<RankEntry>& entries, const std::vector<size_t>& kept,
                                 ThreadPool* pool, EvaluationCache* cache) {
  const GripperParams& g = options.gripper;
  const Eigen::Isometry3d X_WO = options.scene.object_pose();
  parallel_for(pool, kept.size(), [&](size_t k) {
    Grasp& grasp = entries[kept[k]].grasp;
    grasp.source = held_source(c, grasp.X_OG, *grasp.source, g);
    if (options.figures.load && !grasp.required_grip_force_N)
      grasp.required_grip_force_N =
          required_grip_force_of(grasp.contacts, *options.figures.load, X_WO, g.friction);
  });
  std::vector<Grasp*> robust;
  for (size_t i : kept)
    if (!entries[i].has_robust) robust.push_back(&entries[i].grasp);
  add_robust_figures(c, robust, g, options.figures, X_WO, pool, cache);
  std::vector<Grasp> grasps;
  for (size_t i : kept) grasps.push_back(std::move(entries[i].grasp));
  return grasps;
}

}  // namespace

namespace {

// Every option that changes a plan's answer, as exact bytes; none for a scene with a
// mesh obstacle (not worth hashing its geometry).
std::optional<std::string> memo_key(const PlanOptions& o) {
  std::string key;
  auto put = [&](double v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  for (const GripperField& f : gripper_fields()) {  // every field, from the one table
    const double* v = f.values(o.gripper);
    for (int i = 0; i < f.count(); ++i) put(v[i]);
  }
  for (double v : {double(o.max_grasps), double(o.contact_model), double(o.allow_non_force_closure),
                   double(o.rank_by), o.min_separation.position_m, o.min_separation.angle_rad})
    put(v);
  const FigureOptions& f = o.figures;
  put(f.load.has_value());
  if (f.load) {
    put(f.load->mass_kg);
    for (int i = 0; i < 3; ++i) put(f.load->p_OOcm[i]), put(f.load->gravity_W[i]);
  }
  put(f.pose_tolerance.has_value());
  if (f.pose_tolerance) put(f.pose_tolerance->position_m), put(f.pose_tolerance->angle_rad);
  const Eigen::Matrix4d X_WO = o.scene.object_pose().matrix();
  for (int i = 0; i < 16; ++i) put(X_WO(i));
  for (const Obstacle& obstacle : o.scene.obstacles) {
    if (const auto* p = std::get_if<ObstaclePlane>(&obstacle)) {
      put(0), put(p->point_W.x()), put(p->point_W.y()), put(p->point_W.z());
      put(p->normal_W.x()), put(p->normal_W.y()), put(p->normal_W.z());
    } else if (const auto* b = std::get_if<ObstacleBox>(&obstacle)) {
      put(1);
      for (int i = 0; i < 16; ++i) put(b->X_WB.matrix()(i));
      put(b->size.x()), put(b->size.y()), put(b->size.z());
    } else {
      return std::nullopt;
    }
  }
  return key;
}

}  // namespace

namespace {
// plan_uncached() with the contact evaluations and object collisions through `cache`
// (null: none).
PlanResult plan_with(const PlanningContext& c, const PlanOptions& options, ThreadPool* pool,
                     EvaluationCache* cache);
}  // namespace

PlanResult plan(const PlanningContext& c, const PlanOptions& options, ThreadPool* pool) {
  validate(options.gripper);
  validate_ranking(options);
  const auto key = c.memo ? memo_key(options) : std::nullopt;
  if (key) {
    std::lock_guard lock(c.memo->mutex);
    for (const auto& [k, result] : c.memo->entries)
      if (k == *key) return result;
  }
  PlanResult result = plan_with(c, options, pool, c.evaluations.get());
  if (key) {
    std::lock_guard lock(c.memo->mutex);
    const auto& [k, r] = c.memo->entries.emplace_back(*key, result);
    c.memo->bytes += entry_bytes(k, r);
    if (c.memo->entries.size() > PlanMemo::kEntries) {
      const auto& [old_key, old_result] = c.memo->entries.front();
      c.memo->bytes -= entry_bytes(old_key, old_result);
      c.memo->entries.pop_front();
    }
  }
  return result;
}

size_t plan_memo_bytes(const PlanningContext& c) {
  const size_t evaluations = c.evaluations ? c.evaluations->bytes() : 0;
  if (!c.memo) return evaluations;
  std::lock_guard lock(c.memo->mutex);
  return c.memo->bytes + evaluations;
}

PlanResult plan_uncached(const PlanningContext& c, const PlanOptions& options, ThreadPool* pool) {
  return plan_with(c, options, pool, nullptr);
}

namespace {

PlanResult plan_with(const PlanningContext& c, const PlanOptions& options, ThreadPool* pool,
                     EvaluationCache* cache) {
  validate_ranking(options);
  PlanResult result;
  const GripperParams& g = options.gripper;
  CandidateSet set = generate_candidates(*c.mesh, *c.segmentation, g, options.deadline);
  result.stats.candidates = set.candidates.size() + set.duplicates;
  result.stats.duplicates = set.duplicates;
  for (RejectReason r : {RejectReason::width, RejectReason::no_contact, RejectReason::off_target,
                         RejectReason::collision, RejectReason::obstacle,
                         RejectReason::degenerate_contact, RejectReason::not_force_closure})
    result.stats.rejected[r] = 0;
  options.deadline.check();

  const auto scene = make_scene_collision_model(options.scene);
  const Checker checker{c, scene.get(), options.scene.object_pose(), g, cache};
  // The faces' moments this plan's refits need, computed as they are asked for (or
  // kept from the last plan on this mesh: the same numbers). None kept without a cache:
  // plan_uncached() computes everything.
  const std::shared_ptr<const FaceMoments> moments = plan_moments(c, cache != nullptr);
  const Seeds seeds = seed_candidates(c, set, options, *moments, checker, pool, result.stats);
  const std::vector<size_t>& alive = seeds.alive;

  // Refine every survivor: no bound on what refinement gains is known that is tighter
  // than the pads' own (μ·sqrt(w² + l²), about twice the best index on a bottle), so
  // the only ranking that does not depend on max_grasps is the one of them all.
  std::vector<GraspEvaluation> refined(alive.size());
  const std::vector<size_t> order =
      canonical_first(alive.size(), [&](size_t j) { return seeds.evaluations[alive[j]].X_OG; });
  parallel_for(pool, alive.size(), [&](size_t q) {
    if ((q & 15) == 0) options.deadline.check();
    const size_t j = order[q];
    refined[j] = checker.refine(seeds.evaluations[alive[j]], seeds.surfaces[alive[j]]);
  });
  result.stats.refined = alive.size();
  const std::vector<size_t> distinct = distinct_ranking(refined, result.stats);
  options.deadline.check();

  std::vector<RankEntry> entries =
      final_entries(c, set, options, checker, alive, refined, distinct, pool, result.stats);
  options.deadline.check();
  const std::vector<size_t> kept = rank_and_keep(c, options, entries, pool, result.stats, cache);
  result.grasps = complete_kept(c, options, entries, kept, pool, cache);
  for (size_t k = 0; k < result.grasps.size(); ++k)
    result.grasps[k].id = result.grasps[k].rank = int(k);
  result.stats.returned = result.grasps.size();
  return result;
}

}  // namespace

ScoreResult score(const PlanningContext& c, const Eigen::Isometry3d& X_OG,
                  const std::optional<GraspSource>& source, const GripperParams& gripper,
                  ContactModelKind /*model: the figures are the mesh model's*/, const Scene& scene,
                  const FigureOptions& figures) {
  validate(gripper);
  ScoreResult out;
  // The final model, as plan() returns its grasps with: the mesh contact model.
  const GraspSurfaces s = source ? surfaces_for(c, *source, ContactModelKind::mesh)
                                 : untargeted_surfaces(c, ContactModelKind::mesh);
  const auto obstacles = make_scene_collision_model(scene);
  const Eigen::Isometry3d X_WO = scene.object_pose();
  const GraspEvaluation e = Checker{c, obstacles.get(), X_WO, gripper, nullptr}.evaluate(X_OG, s);
  out.reject = e.reject;
  out.grasp = to_grasp(e, source);
  if (e.reject != RejectReason::none) return out;
  Grasp& g = out.grasp;
  g.epsilon = epsilon_of(c, g, gripper);
  if (figures.load)
    g.required_grip_force_N =
        required_grip_force_of(g.contacts, *figures.load, X_WO, gripper.friction);
  add_robust_figures(c, {&g}, gripper, figures, X_WO, nullptr);
  return out;
}

}  // namespace quadgrasp
