#include "core/planner.h"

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
};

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

GraspSurfaces surfaces_for(const PlanningContext& c, const GraspSource& source, ContactModelKind model) {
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
      e.reject = check_collisions(*context.collision, context.mesh_surface.bvh, scene, X_WO, e.X_OG, e.width_m, gripper);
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
        if (m.reject == RejectReason::none) free = mid, next = m;
        else blocked = mid;
      }
      return next;
    }
    return e;
  }

  // Slide along y_G to maximise the index: a coarse pass over ±w/2, then ±w/8 around
  // the best. Keeps the seed when nothing collision-free beats it.
  GraspEvaluation refine(const GraspEvaluation& seed, const GraspSurfaces& s) const {
    GraspEvaluation best = seed;
    auto try_offset = [&](const Eigen::Isometry3d& from, double dy) {
      Eigen::Isometry3d X = from;
      X.translation() += dy * from.linear().col(1);
      GraspEvaluation e = evaluate(X, s);
      if (e.reject == RejectReason::none && e.stability_index > best.stability_index) best = e;
    };
    const Eigen::Isometry3d origin = seed.X_OG;
    const double w = gripper.pad_width;
    for (double dy : {-w / 2, -w / 4, w / 4, w / 2}) try_offset(origin, dy);
    const Eigen::Isometry3d centre = best.X_OG;
    for (double dy : {-w / 8, w / 8}) try_offset(centre, dy);
    return best;
  }
};

Grasp to_grasp(const GraspEvaluation& e, std::optional<GraspSource> source) {
  Grasp g;
  g.source = std::move(source);
  g.X_OG = e.X_OG;
  g.width_m = e.width_m;
  g.contacts = e.pads;
  g.stability_index = e.stability_index;
  return g;
}

double epsilon_of(const PlanningContext& c, const Grasp& g, const GripperParams& gripper) {
  std::vector<SoftContact> contacts;
  for (const PadContact& pad : g.contacts) contacts.push_back({pad.p_O, -pad.n_O, pad.e_n});
  return ferrari_canny_epsilon(contacts, gripper.friction, c.mass.centre_of_mass, c.mass.max_radius_m);
}

}  // namespace

namespace {

// Every option that changes a plan's answer, as exact bytes; none for a scene with a
// mesh obstacle (not worth hashing its geometry).
std::optional<std::string> memo_key(const PlanOptions& o) {
  std::string key;
  auto put = [&](double v) { key.append(reinterpret_cast<const char*>(&v), sizeof v); };
  const GripperParams& g = o.gripper;
  for (double v : {g.max_opening, g.min_opening, g.pad_width, g.pad_length, g.finger_thickness, g.finger_length,
                   g.palm_size.x(), g.palm_size.y(), g.palm_size.z(), g.closing_depth, g.friction,
                   g.pregrasp_distance, g.clearance, double(o.max_grasps), double(o.contact_model)})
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
    c.memo->entries.emplace_back(*key, result);
    if (c.memo->entries.size() > PlanMemo::kEntries) c.memo->entries.pop_front();
  }
  return result;
}

PlanResult plan_uncached(const PlanningContext& c, const PlanOptions& options, ThreadPool* pool) {
  PlanResult result;
  const GripperParams& g = options.gripper;
  CandidateSet set = generate_candidates(*c.mesh, *c.segmentation, g);
  result.stats.candidates = set.candidates.size() + set.duplicates;
  result.stats.duplicates = set.duplicates;
  for (RejectReason r : {RejectReason::width, RejectReason::no_contact, RejectReason::off_target,
                         RejectReason::collision, RejectReason::obstacle, RejectReason::degenerate_contact,
                         RejectReason::not_force_closure})
    result.stats.rejected[r] = 0;
  options.deadline.check();

  const auto scene = make_scene_collision_model(options.scene);
  const Checker checker{c, scene.get(), options.scene.object_pose(), g};

  // Seed evaluation of every candidate.
  const size_t n = set.candidates.size();
  std::vector<GraspEvaluation> seeds(n);
  std::vector<GraspSurfaces> surfaces(n);
  parallel_for(pool, n, [&](size_t i) {
    if ((i & 15) == 0) options.deadline.check();
    surfaces[i] = surfaces_for(c, set.candidates[i].source, options.contact_model);
    seeds[i] = checker.seed(set.candidates[i].X_OG, surfaces[i]);
  });
  std::vector<size_t> alive;
  for (size_t i = 0; i < n; ++i) {
    if (seeds[i].reject == RejectReason::none) alive.push_back(i);
    else ++result.stats.rejected[seeds[i].reject];
  }
  std::sort(alive.begin(), alive.end(),
            [&](size_t a, size_t b) { return seeds[a].stability_index > seeds[b].stability_index; });

  // Refine the best few.
  const size_t pool_size = std::min(alive.size(), std::max<size_t>(12, 2 * options.max_grasps));
  std::vector<GraspEvaluation> refined(pool_size);
  parallel_for(pool, pool_size, [&](size_t j) {
    options.deadline.check();
    refined[j] = checker.refine(seeds[alive[j]], surfaces[alive[j]]);
  });
  result.stats.refined = pool_size;
  std::vector<size_t> order(pool_size);
  for (size_t j = 0; j < pool_size; ++j) order[j] = j;
  std::stable_sort(order.begin(), order.end(),
                   [&](size_t a, size_t b) { return refined[a].stability_index > refined[b].stability_index; });

  // Drop repeats (refinement can bring two seeds to one pose), keep the best max_grasps.
  for (size_t j : order) {
    const bool repeat = std::any_of(result.grasps.begin(), result.grasps.end(),
                                    [&](const Grasp& kept) { return same_grasp_pose(kept.X_OG, refined[j].X_OG); });
    if (repeat) {
      ++result.stats.duplicates;
      continue;
    }
    if (result.grasps.size() < options.max_grasps)
      result.grasps.push_back(to_grasp(refined[j], set.candidates[alive[j]].source));
  }
  options.deadline.check();
  parallel_for(pool, result.grasps.size(),
               [&](size_t k) { result.grasps[k].epsilon = epsilon_of(c, result.grasps[k], g); });
  for (size_t k = 0; k < result.grasps.size(); ++k) result.grasps[k].id = result.grasps[k].rank = int(k);
  result.stats.returned = result.grasps.size();
  return result;
}

ScoreResult score(const PlanningContext& c, const Eigen::Isometry3d& X_OG, const std::optional<GraspSource>& source,
                  const GripperParams& gripper, ContactModelKind model, const Scene& scene) {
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
  const GraspEvaluation e = Checker{c, obstacles.get(), scene.object_pose(), gripper}.evaluate(X_OG, s);
  out.reject = e.reject;
  out.grasp = to_grasp(e, source);
  if (e.reject == RejectReason::none) out.grasp.epsilon = epsilon_of(c, out.grasp, gripper);
  return out;
}

}  // namespace quadgrasp
