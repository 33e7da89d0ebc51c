#include "core/planning/grasp_figures.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "core/mechanics/grip_force.h"
#include "core/planning/evaluation_cache.h"

namespace quadgrasp {

GraspSurfaces surfaces_for(const PlanningContext& c, const GraspSource& source,
                           ContactModelKind model, const FaceMoments* moments) {
  GraspSurfaces s;
  s.mesh = c.mesh;
  s.mesh_surface = &c.mesh_surface;
  s.cluster_of_face = &c.cluster_of_face[source.level];
  s.target_clusters = source.clusters;
  std::sort(s.target_clusters.begin(), s.target_clusters.end());
  s.model = model;
  s.face_moments = moments;
  if (source.ccp) s.ccp = source.ccp, s.ccp_cluster = source.clusters[0];
  return s;
}

GraspSurfaces untargeted_surfaces(const PlanningContext& c, ContactModelKind model,
                                  const FaceMoments* moments) {
  GraspSurfaces s;
  s.mesh = c.mesh;
  s.mesh_surface = &c.mesh_surface;
  s.face_moments = moments;
  s.model = model;
  return s;
}

GraspEvaluation evaluate_contact(const PlanningContext& c, EvaluationCache* cache,
                                 const Eigen::Isometry3d& X_OG, const GraspSurfaces& s,
                                 const GripperParams& gripper, const PadSampling& sampling) {
  if (!cache) return evaluate_grasp(X_OG, s, gripper, sampling);
  const int level = s.cluster_of_face ? int(s.cluster_of_face - c.cluster_of_face.data()) : -1;
  return cache->evaluate(X_OG, s, level, gripper, sampling);
}

Grasp to_grasp(const GraspEvaluation& e, std::optional<GraspSource> source) {
  Grasp g;
  g.source = std::move(source);
  g.X_OG = e.X_OG;
  g.width_m = e.width_m;
  g.contacts = e.contacts;
  g.stability_index = e.stability_index;
  return g;
}

namespace {

// The perturbed poses' pads are sampled more coarsely than the default (12 coarse
// spans, 256 fine cells): 6 spans (6.3 mm on a 38 mm pad) and 64 cells cost a third
// and stay within 1 % of it on the shipped bottle's waist, off it and on its body.
// Only their indices and forces are kept: no stress model named.
constexpr PadSampling kPerturbedSampling{6, 64, false};

SoftContact soft_contact(const PadContact& pad) {
  return {pad.p_OC, -pad.n_O, pad.e_n};  // the push: inward
}

}  // namespace

double epsilon_of(const PlanningContext& c, const Grasp& g, const GripperParams& gripper) {
  const std::vector<SoftContact> contacts = {soft_contact(g.contacts[0]),
                                             soft_contact(g.contacts[1])};
  return ferrari_canny_epsilon(contacts, gripper.friction, c.mass.p_OOcm, c.mass.max_radius_m);
}

double required_grip_force_of(const std::array<PadContact, 2>& contacts, const ObjectLoad& load,
                              const Eigen::Isometry3d& X_WO, double friction) {
  GripLoad l;
  l.force_O = X_WO.linear().transpose() * (load.mass_kg * load.gravity_W);
  l.p_OOcm = load.p_OOcm;
  const double n =
      required_grip_force(soft_contact(contacts[0]), soft_contact(contacts[1]), friction, l);
  return std::isnan(n) ? std::numeric_limits<double>::infinity() : n;
}

std::array<Eigen::Isometry3d, kPerturbedPoses> perturbed_poses(const Eigen::Isometry3d& X_OG,
                                                               const PoseTolerance& tolerance) {
  const double p = tolerance.position_m, a = tolerance.angle_rad;
  std::array<Eigen::Isometry3d, kPerturbedPoses> X;
  for (int i = 0; i < kPerturbedPoses; ++i) {
    Eigen::Isometry3d X_GD = Eigen::Isometry3d::Identity();  // D: the perturbed gripper
    const double sign = i % 2 == 0 ? 1.0 : -1.0;
    switch (i / 2) {
      case 0:
        X_GD.translation() = Eigen::Vector3d(0, sign * p, 0);
        break;
      case 1:
        X_GD.translation() = Eigen::Vector3d(0, 0, sign * p);
        break;
      case 2:
        X_GD.linear() = Eigen::AngleAxisd(sign * a, Eigen::Vector3d::UnitX()).toRotationMatrix();
        break;
      default:
        X_GD.linear() = Eigen::AngleAxisd(sign * a, Eigen::Vector3d::UnitY()).toRotationMatrix();
        break;
    }
    X[i] = X_OG * X_GD;
  }
  return X;
}

std::vector<size_t> canonical_first(size_t n,
                                    const std::function<Eigen::Isometry3d(size_t)>& pose) {
  std::vector<size_t> order, turned;
  for (size_t i = 0; i < n; ++i) (is_canonical_grasp_pose(pose(i)) ? order : turned).push_back(i);
  order.insert(order.end(), turned.begin(), turned.end());
  return order;
}

void add_robust_figures(const PlanningContext& c, const std::vector<Grasp*>& grasps,
                        const GripperParams& gripper, const FigureOptions& figures,
                        const Eigen::Isometry3d& X_WO, ThreadPool* pool, EvaluationCache* cache) {
  if (!figures.pose_tolerance || grasps.empty()) return;
  constexpr double kInf = std::numeric_limits<double>::infinity();
  struct Perturbed {
    double index = 0, force_N = kInf;
  };
  std::vector<Perturbed> out(grasps.size() * kPerturbedPoses);
  const GraspSurfaces s = untargeted_surfaces(c, ContactModelKind::mesh);
  const std::vector<size_t> order =
      canonical_first(out.size(), [&](size_t k) { return grasps[k / kPerturbedPoses]->X_OG; });
  parallel_for(pool, out.size(), [&](size_t q) {
    const size_t k = order[q];
    const Grasp& g = *grasps[k / kPerturbedPoses];
    const Eigen::Isometry3d X =
        perturbed_poses(g.X_OG, *figures.pose_tolerance)[k % kPerturbedPoses];
    const GraspEvaluation e = evaluate_contact(c, cache, X, s, gripper, kPerturbedSampling);
    if (e.reject != RejectReason::none) return;  // index 0, no force holds
    out[k].index = e.stability_index;
    if (figures.load)
      out[k].force_N = required_grip_force_of(e.contacts, *figures.load, X_WO, gripper.friction);
  });
  for (size_t i = 0; i < grasps.size(); ++i) {
    Grasp& g = *grasps[i];
    double index = g.stability_index, force = g.required_grip_force_N.value_or(0);
    for (int k = 0; k < kPerturbedPoses; ++k) {
      index = std::min(index, out[i * kPerturbedPoses + k].index);
      force = std::max(force, out[i * kPerturbedPoses + k].force_N);
    }
    g.robust_index = index;
    if (figures.load) g.robust_required_grip_force_N = force;
  }
}

// Each pad's pressed region is sampled on the mesh, an 11 × 7 lattice (about 2 mm
// across the pad's width, the direction refinement slides in): a lattice point is
// pressed where the surface lies within closing_depth of the pad's first touch,
// weighted by that indentation. A cluster with under 2 % of the indentation of the
// source's clusters (a speck, as the contact model counts them) is not pressed.
std::optional<GraspSource> held_source(const PlanningContext& c, const Eigen::Isometry3d& X_OG,
                                       const GraspSource& source, const GripperParams& g) {
  if (source.type != GraspSourceType::constriction || source.clusters.size() != 2) return source;
  constexpr int ny = 11, nz = 7;
  const std::vector<int32_t>& cluster_of_face = c.cluster_of_face[source.level];
  double pressed[2] = {0, 0};
  for (int k : {1, -1}) {
    const Eigen::Isometry3d X_OP = open_pad_frame(X_OG, k, g.max_opening);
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

}  // namespace quadgrasp
