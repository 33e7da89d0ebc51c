#include "core/planning/planner.h"

#include <algorithm>
#include <cmath>
#include <deque>
#include <mutex>
#include <string>

namespace quadgrasp {

struct PlanMemo {
  static constexpr size_t kEntries = 32;
  std::mutex mutex;
  std::deque<std::pair<std::string, PlanResult>> entries;  // oldest first
  size_t bytes = sizeof(PlanMemo);                         // of all the entries, see entry_bytes()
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

}  // namespace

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

PlanningContext make_planning_context(const Mesh& mesh, const Segmentation& segmentation) {
  PlanningContext c;
  c.mesh = &mesh;
  c.segmentation = &segmentation;
  c.mesh_surface = make_mesh_ray_surface(mesh);
  c.face_moments = face_moments(mesh);
  c.collision = make_object_collision_model(mesh);
  for (const auto& level : segmentation.levels) {
    std::vector<int32_t> of_face(mesh.faces.size(), -1);
    for (const auto& cluster : level.clusters)
      for (int32_t f : cluster.faces) of_face[f] = cluster.id;
    c.cluster_of_face.push_back(std::move(of_face));
  }
  c.mass = mass_properties(mesh);
  c.memo = std::make_shared<PlanMemo>();
  return c;
}

namespace {

GraspSurfaces surfaces_for(const PlanningContext& c, const GraspSource& source,
                           ContactModelKind model) {
  GraspSurfaces s;
  s.mesh = c.mesh;
  s.mesh_surface = &c.mesh_surface;
  s.cluster_of_face = &c.cluster_of_face[source.level];
  s.target_clusters = source.clusters;
  std::sort(s.target_clusters.begin(), s.target_clusters.end());
  s.model = model;
  s.face_moments = &c.face_moments;
  if (source.ccp) s.ccp = source.ccp, s.ccp_cluster = source.clusters[0];
  return s;
}

// What a candidate is checked against besides its own surfaces.
struct Checker {
  const PlanningContext& context;
  const SceneCollisionModel* scene;
  Eigen::Isometry3d X_WO;
  const GripperParams& gripper;

  // Contact, then collision: the cheap rejections first.
  GraspEvaluation evaluate(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s) const {
    GraspEvaluation e = evaluate_grasp(X_OG, s, gripper);
    if (e.reject == RejectReason::none)
      e.reject = check_collisions(*context.collision, context.mesh_surface.bvh, scene, X_WO, e.X_OG,
                                  e.width_m, gripper);
    return e;
  }

  // The seed, backed off along −z_G while the palm or finger roots hit something: steps
  // of a quarter pad length up to one pad length, then halving back towards the last
  // blocked offset to keep the pads as deep as the gripper allows.
  GraspEvaluation seed(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s) const {
    auto backed = [&](double d) {
      Eigen::Isometry3d X = X_OG;
      X.translation() -= d * X_OG.linear().col(2);
      return evaluate(X, s);
    };
    GraspEvaluation e = backed(0);
    if (e.reject != RejectReason::collision && e.reject != RejectReason::obstacle) return e;
    const double step = gripper.pad_length / 4;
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
      GraspEvaluation e = evaluate_grasp(X, s, gripper);
      if (e.reject != RejectReason::none || !(e.stability_index > best.stability_index)) return;
      e.reject = check_collisions(*context.collision, context.mesh_surface.bvh, scene, X_WO, e.X_OG,
                                  e.width_m, gripper);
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

Grasp to_grasp(const GraspEvaluation& e, std::optional<GraspSource> source) {
  Grasp g;
  g.source = std::move(source);
  g.X_OG = e.X_OG;
  g.width_m = e.width_m;
  g.contacts = e.contacts;
  g.stability_index = e.stability_index;
  return g;
}

double epsilon_of(const PlanningContext& c, const Grasp& g, const GripperParams& gripper) {
  std::vector<SoftContact> contacts;
  for (const PadContact& pad : g.contacts)
    contacts.push_back({pad.p_OC, -pad.n_O, pad.e_n});  // the push: inward
  return ferrari_canny_epsilon(contacts, gripper.friction, c.mass.p_OOcm, c.mass.max_radius_m);
}

// What a grasp holds at its final pose. Refinement slides a constriction's pads along
// its axis, sometimes off the crease onto one of its two clusters: the label then names
// that cluster with its own type (and no cutting plane). Each pad's pressed region is
// sampled on the mesh, an 11 × 7 lattice (about 2 mm across the pad's width, the
// direction refinement slides in): a lattice point is pressed where the surface lies
// within closing_depth of the pad's first touch, weighted by that indentation. A cluster
// with under 2 % of the indentation of the source's clusters (a speck, as the contact
// model counts them) is not pressed. Other sources, and a constriction whose pads
// press both of its clusters, keep their label.
std::optional<GraspSource> held_source(const PlanningContext& c, const GraspEvaluation& e,
                                       const GraspSource& source, const GripperParams& g) {
  if (source.type != GraspSourceType::constriction || source.clusters.size() != 2) return source;
  constexpr int ny = 11, nz = 7;
  const std::vector<int32_t>& cluster_of_face = c.cluster_of_face[source.level];
  double pressed[2] = {0, 0};
  for (int k : {1, -1}) {
    const Eigen::Isometry3d X_OP = open_pad_frame(e.X_OG, k, g.max_opening);
    const Eigen::Vector3d d_O = X_OP.linear().col(0);
    RayHit hits[ny * nz];
    double t_min = kNoHit;
    for (int iy = 0; iy < ny; ++iy)
      for (int iz = 0; iz < nz; ++iz) {
        const double y = g.pad_width * (double(iy) / (ny - 1) - 0.5),
                     z = g.pad_length * (double(iz) / (nz - 1) - 0.5);
        RayHit& hit = hits[iy * nz + iz];
        hit = first_front_hit(c.mesh_surface.bvh, X_OP * Eigen::Vector3d(0, y, z), d_O);
        if (hit.face >= 0) t_min = std::min(t_min, hit.t);
      }
    for (const RayHit& hit : hits) {
      if (hit.face < 0 || !(hit.t < t_min + g.closing_depth)) continue;
      const int32_t cluster = cluster_of_face[hit.face];
      for (int i = 0; i < 2; ++i)
        if (cluster == source.clusters[i]) pressed[i] += g.closing_depth - (hit.t - t_min);
    }
  }
  const double total = pressed[0] + pressed[1];
  if (!(total > 0)) return source;
  for (int i = 0; i < 2; ++i) {
    if (pressed[1 - i] >= 0.02 * total) continue;
    const Cluster& held = c.segmentation->levels[source.level].clusters[source.clusters[i]];
    GraspSource single{GraspSourceType::ellipsoid, source.level, {held.id}, std::nullopt};
    switch (held.form.type) {
      case QuadricType::elliptic_cylinder:
        single.type = GraspSourceType::elliptic_cylinder;
        break;
      case QuadricType::one_sheet_hyperboloid:
        single.type = GraspSourceType::one_sheet_hyperboloid;
        break;
      default:
        break;  // a constriction joins quadrics only: ellipsoid
    }
    return single;
  }
  return source;
}

// The steps of plan_uncached(), in the order it takes them.

// Every candidate's seed (contact, then collision, backed off where blocked) and the
// surfaces it is judged on; the survivors, in candidate order; the others counted.
struct Seeds {
  std::vector<GraspEvaluation> evaluations;
  std::vector<GraspSurfaces> surfaces;
  std::vector<size_t> alive;
};
Seeds seed_candidates(const PlanningContext& c, const CandidateSet& set, const PlanOptions& options,
                      const Checker& checker, ThreadPool* pool, PlanStats& stats) {
  const size_t n = set.candidates.size();
  Seeds seeds{std::vector<GraspEvaluation>(n), std::vector<GraspSurfaces>(n), {}};
  parallel_for(pool, n, [&](size_t i) {
    if ((i & 15) == 0) options.deadline.check();
    seeds.surfaces[i] = surfaces_for(c, set.candidates[i].source, options.contact_model);
    seeds.evaluations[i] = checker.seed(set.candidates[i].X_OG, seeds.surfaces[i]);
  });
  for (size_t i = 0; i < n; ++i) {
    if (seeds.evaluations[i].reject == RejectReason::none)
      seeds.alive.push_back(i);
    else
      ++stats.rejected[seeds.evaluations[i].reject];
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

// Down the ranking until max_grasps are kept: epsilon (and the label of what the pads
// hold) for a batch of as many as are still missing, in parallel, then kept in order.
void keep_down_ranking(const PlanningContext& c, const CandidateSet& set,
                       const PlanOptions& options, const std::vector<size_t>& alive,
                       const std::vector<GraspEvaluation>& refined,
                       const std::vector<size_t>& distinct, ThreadPool* pool, PlanResult& result) {
  const GripperParams& g = options.gripper;
  for (size_t next = 0; next < distinct.size() && result.grasps.size() < options.max_grasps;) {
    const size_t batch =
        std::min(distinct.size() - next, options.max_grasps - result.grasps.size());
    std::vector<Grasp> grasps(batch);
    parallel_for(pool, batch, [&](size_t b) {
      const size_t j = distinct[next + b];
      const GraspEvaluation& e = refined[j];
      grasps[b] = to_grasp(e, held_source(c, e, set.candidates[alive[j]].source, g));
      grasps[b].epsilon = epsilon_of(c, grasps[b], g);
    });
    for (Grasp& grasp : grasps) {
      if (!(grasp.epsilon > 0)) {
        ++result.stats.rejected[RejectReason::not_force_closure];
        if (!options.allow_non_force_closure) continue;
      }
      if (result.grasps.size() < options.max_grasps) result.grasps.push_back(std::move(grasp));
    }
    next += batch;
    options.deadline.check();
  }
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
  for (double v :
       {double(o.max_grasps), double(o.contact_model), double(o.allow_non_force_closure)})
    put(v);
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

PlanResult plan(const PlanningContext& c, const PlanOptions& options, ThreadPool* pool) {
  validate(options.gripper);
  const auto key = c.memo ? memo_key(options) : std::nullopt;
  if (key) {
    std::lock_guard lock(c.memo->mutex);
    for (const auto& [k, result] : c.memo->entries)
      if (k == *key) return result;
  }
  PlanResult result = plan_uncached(c, options, pool);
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
  if (!c.memo) return 0;
  std::lock_guard lock(c.memo->mutex);
  return c.memo->bytes;
}

PlanResult plan_uncached(const PlanningContext& c, const PlanOptions& options, ThreadPool* pool) {
  PlanResult result;
  const GripperParams& g = options.gripper;
  CandidateSet set = generate_candidates(*c.mesh, *c.segmentation, g);
  result.stats.candidates = set.candidates.size() + set.duplicates;
  result.stats.duplicates = set.duplicates;
  for (RejectReason r : {RejectReason::width, RejectReason::no_contact, RejectReason::off_target,
                         RejectReason::collision, RejectReason::obstacle,
                         RejectReason::degenerate_contact, RejectReason::not_force_closure})
    result.stats.rejected[r] = 0;
  options.deadline.check();

  const auto scene = make_scene_collision_model(options.scene);
  const Checker checker{c, scene.get(), options.scene.object_pose(), g};
  const Seeds seeds = seed_candidates(c, set, options, checker, pool, result.stats);
  const std::vector<size_t>& alive = seeds.alive;

  // Refine every survivor: no bound on what refinement gains is known that is tighter
  // than the pads' own (μ·sqrt(w² + l²), about twice the best index on a bottle), so
  // the only ranking that does not depend on max_grasps is the one of them all.
  std::vector<GraspEvaluation> refined(alive.size());
  parallel_for(pool, alive.size(), [&](size_t j) {
    if ((j & 15) == 0) options.deadline.check();
    refined[j] = checker.refine(seeds.evaluations[alive[j]], seeds.surfaces[alive[j]]);
  });
  result.stats.refined = alive.size();
  const std::vector<size_t> distinct = distinct_ranking(refined, result.stats);
  options.deadline.check();

  keep_down_ranking(c, set, options, alive, refined, distinct, pool, result);
  for (size_t k = 0; k < result.grasps.size(); ++k)
    result.grasps[k].id = result.grasps[k].rank = int(k);
  result.stats.returned = result.grasps.size();
  return result;
}

ScoreResult score(const PlanningContext& c, const Eigen::Isometry3d& X_OG,
                  const std::optional<GraspSource>& source, const GripperParams& gripper,
                  ContactModelKind model, const Scene& scene, const FigureOptions& figures) {
  (void)figures;  // issue 11: the load and robust figures (not computed yet)
  validate(gripper);
  ScoreResult out;
  GraspSurfaces s;
  if (source) {
    s = surfaces_for(c, *source, model);
  } else {
    // No target: each pad is judged on whatever it touches first.
    s.mesh = c.mesh;
    s.mesh_surface = &c.mesh_surface;
    s.face_moments = &c.face_moments;
    s.model = model;
  }
  const auto obstacles = make_scene_collision_model(scene);
  const GraspEvaluation e =
      Checker{c, obstacles.get(), scene.object_pose(), gripper}.evaluate(X_OG, s);
  out.reject = e.reject;
  out.grasp = to_grasp(e, source);
  if (e.reject == RejectReason::none) out.grasp.epsilon = epsilon_of(c, out.grasp, gripper);
  return out;
}

}  // namespace quadgrasp
