#include "api/warnings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <utility>

#include "core/grasp/candidates.h"
#include "core/import/mesh_import.h"

namespace quadgrasp::api {
namespace {

std::string format(const char* fmt, double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

std::string format_area(double m2) {
  if (m2 < 1e-4) return format("%.3g mm²", m2 * 1e6);
  if (m2 < 1) return format("%.3g cm²", m2 * 1e4);
  return format("%.3g m²", m2);
}

// "110 × 130 × 300 mm": one unit for the three sides, that of the largest.
std::string format_box(const Eigen::Vector3d& size) {
  const bool metres = size.maxCoeff() >= 1;
  const double scale = metres ? 1 : 1000;
  std::string out;
  for (int i = 0; i < 3; ++i) out += (i ? " × " : "") + format("%.3g", size[i] * scale);
  return out + (metres ? " m" : " mm");
}

std::string_view reject_explanation(RejectReason r) {
  switch (r) {
    case RejectReason::width:
      return "what lies between the pads is outside the stroke";
    case RejectReason::no_contact:
      return "a pad touches nothing on its way in";
    case RejectReason::off_target:
      return "a pad lands off the target surface";
    case RejectReason::collision:
      return "the gripper hits the object";
    case RejectReason::obstacle:
      return "the gripper hits an obstacle";
    case RejectReason::degenerate_contact:
      return "a pad's contact is a sliver or a speck";
    case RejectReason::not_force_closure:
      return "the grasp is not force closure (epsilon 0)";
    case RejectReason::none:
      break;
  }
  return "";
}

std::string stroke(const GripperParams& g) {
  return "[" + format_length(g.min_opening) + ", " + format_length(g.max_opening) + "]";
}

// "under min_opening + 2 × closing_depth (4 mm): each pad presses closing_depth deep":
// why the pads cannot pinch a part that thin (too_thin()).
std::string under_the_pads_depth(const GripperParams& g) {
  return "under min_opening + 2 × closing_depth (" +
         format_length(g.min_opening + 2 * g.closing_depth) +
         "): each pad presses closing_depth deep";
}

// "the object is 200 × 150 × 300 mm (bounding box), wider than max_opening 85 mm along
// every side".
std::string wider_than_the_stroke(const Eigen::Vector3d& size, const GripperParams& g) {
  return "the object is " + format_box(size) + " (bounding box), wider than max_opening " +
         format_length(g.max_opening) + " along every side";
}

std::string plan_no_grasp(const WarningInputs& in, const Eigen::Vector3d& size) {
  const PlanStats& s = in.plan->stats;
  const GripperParams& g = *in.gripper;
  std::vector<std::pair<size_t, RejectReason>> reasons;
  size_t rejected = 0;
  for (const auto& [reason, count] : s.rejected)
    if (count > 0) {
      reasons.push_back({count, reason});
      rejected += count;
    }
  if (rejected > 0) {
    // By decreasing count; ties in the order of the enum (std::map's order).
    std::stable_sort(reasons.begin(), reasons.end(),
                     [](const auto& a, const auto& b) { return a.first > b.first; });
    std::string out = "no grasp: " + std::to_string(rejected) + " candidate" +
                      (rejected == 1 ? "" : "s") + " rejected (";
    for (size_t i = 0; i < reasons.size(); ++i)
      out += (i ? ", " : "") + std::string(to_string(reasons[i].second)) + " " +
             std::to_string(reasons[i].first);
    out += ")";
    if (reasons[0].second == RejectReason::width)
      out += "; the object is " + format_box(size) + " (bounding box), the stroke " + stroke(g);
    else if (size.minCoeff() > g.max_opening)  // whatever else rejected them
      out += "; " + wider_than_the_stroke(size, g);
    if (s.too_thin > 0)
      out += "; " + std::to_string(s.too_thin) + " closed on a part as thin as " +
             format_length(s.thinnest_m) + ", " + under_the_pads_depth(g) +
             "; a smaller closing_depth pinches thinner parts";
    return out;
  }
  if (s.candidates > 0)  // every candidate a repeat of another: cannot happen without a kept one
    return "no grasp: " + std::to_string(s.candidates) + " candidates, none kept";
  if (size.minCoeff() > g.max_opening)
    return "no grasp: no candidate: " + wider_than_the_stroke(size, g);
  // The largest cluster, and by type those that can carry a pad: when there are some,
  // they gave no candidate because their shapes are none that candidates.h grasps (its
  // table) and no two of them face each other.
  const Cluster* largest = nullptr;
  std::map<std::string_view, size_t> holding;
  if (in.segmentation)
    for (const auto& level : in.segmentation->levels)
      for (const auto& c : level.clusters) {
        if (!largest || c.area_m2 > largest->area_m2) largest = &c;
        if (cluster_can_hold_a_pad(c, g)) ++holding[to_string(c.form.type)];
      }
  if (!largest) return "no grasp: no candidate: the segmentation has no cluster";
  if (!holding.empty()) {
    std::string out = "no grasp: no candidate: the clusters large enough to carry a pad (";
    for (auto it = holding.begin(); it != holding.end(); ++it)
      out += (it == holding.begin() ? "" : ", ") + std::string(it->first) + " " +
             std::to_string(it->second);
    return out +
           ", over all levels) have no shape a grasp is planned on (an ellipsoid, a cylinder, a "
           "hyperboloid with its waist inside, a taper, a constriction between two quadrics), "
           "and no two planes face each other within max_opening " +
           format_length(g.max_opening);
  }
  // cluster_can_hold_a_pad()'s two measures: the largest cluster's and what a pad needs.
  return "no grasp: no candidate: no cluster is large enough to carry a pad (the largest has " +
         std::to_string(largest->faces.size()) + " face" + (largest->faces.size() == 1 ? "" : "s") +
         ", " + format_area(largest->area_m2) + " and is " +
         format_length(cluster_width(*largest)) + " across; a pad of " +
         format_length(g.pad_width) + " × " + format_length(g.pad_length) + " needs " +
         format_area(kPadShare * g.pad_width * g.pad_width) + " (pad_width²/4) and " +
         format_length(kPadShare * g.pad_width) + " across (pad_width/4))";
}

std::string unit_hint(double largest_side_m, std::string_view unit) {
  const auto read_in = parse_length_unit(unit);
  std::string out = "is the unit right? it was read in " + std::string(unit);
  if (!read_in) return out;
  // The other unit that brings the object nearest a hand-held 10 cm, if any fits.
  const double numbers = largest_side_m / metres_per_unit(*read_in);
  std::optional<LengthUnit> best;
  double best_distance = INFINITY;
  for (LengthUnit u : {LengthUnit::m, LengthUnit::cm, LengthUnit::mm, LengthUnit::in}) {
    const double side = numbers * metres_per_unit(u);
    if (u == *read_in || side > kLargeObject_m || side < kSmallObject_m) continue;
    const double distance = std::abs(std::log(side / 0.1));
    if (distance < best_distance) best_distance = distance, best = u;
  }
  if (best)
    out += "; with unit " + std::string(to_string(*best)) + " it would be " +
           format_length(numbers * metres_per_unit(*best));
  return out;
}

std::vector<std::string> below_planes(const Mesh& mesh, const Scene& scene) {
  std::vector<std::string> out;
  const Eigen::Isometry3d X_WO = scene.object_pose();
  for (size_t i = 0; i < scene.obstacles.size(); ++i) {
    const auto* plane = std::get_if<ObstaclePlane>(&scene.obstacles[i]);
    if (!plane) continue;
    double deepest = 0;
    size_t behind = 0;
    for (const Eigen::Vector3d& p_OV : mesh.vertices) {
      const double depth = -plane->normal_W.dot(X_WO * p_OV - plane->point_W);
      if (depth > kBelowPlane_m) ++behind;
      deepest = std::max(deepest, depth);
    }
    if (deepest <= kBelowPlane_m) continue;
    out.push_back(
        "the object lies up to " + format_length(deepest) + " below obstacles[" +
        std::to_string(i) + "] (a plane): " + std::to_string(behind) + " of its " +
        std::to_string(mesh.vertices.size()) + " vertices are behind it; " +
        (scene.X_WO
             ? "is object_pose right?"
             : "is the plane right? (no object_pose was given: the world frame is the object's)"));
  }
  return out;
}

// "grasps 3, 7" / "grasp 3" / "this pose": the grasps whose figure `of` is +inf.
std::vector<std::string> grip_force_warnings(const std::vector<const Grasp*>& grasps, bool score,
                                             const GripperParams* gripper) {
  std::vector<std::string> out;
  auto named = [&](std::optional<double> Grasp::*of) -> std::string {
    std::string ids;
    size_t n = 0;
    for (const Grasp* g : grasps)
      if ((g->*of) && std::isinf(*(g->*of))) ids += (n++ ? ", " : "") + std::to_string(g->id);
    if (n == 0) return "";
    return score ? "at this pose" : (n == 1 ? "in grasp " : "in grasps ") + ids;
  };
  const std::string inf = named(&Grasp::required_grip_force_N);
  if (!inf.empty())
    out.push_back("no grip force holds the object's weight " + inf +
                  " (the pads cannot resist its wrench at any force): "
                  "required_grip_force is left out" +
                  (gripper && gripper->max_grip_force ? ", holds is false" : ""));
  const std::string robust_inf = named(&Grasp::robust_required_grip_force_N);
  if (!robust_inf.empty())
    out.push_back("no grip force holds the object's weight at every pose within pose_tolerance " +
                  robust_inf + ": robust_required_grip_force is left out");
  if (gripper && gripper->max_grip_force) {
    const Grasp* least = nullptr;
    for (const Grasp* g : grasps)
      if (g->required_grip_force_N && std::isfinite(*g->required_grip_force_N) &&
          (!least || *g->required_grip_force_N < *least->required_grip_force_N))
        least = g;
    const bool any_required = std::any_of(grasps.begin(), grasps.end(), [](const Grasp* g) {
      return g->required_grip_force_N.has_value();
    });
    const double max = *gripper->max_grip_force;
    if (any_required && (!least || *least->required_grip_force_N > max))
      out.push_back(
          std::string(score ? "this pose does not hold" : "none of the grasps holds") +
          " with max_grip_force " + format("%.3g N", max) +
          (least ? ": " + std::string(score ? "it needs " : "the least required_grip_force is ") +
                       format("%.3g N", *least->required_grip_force_N) +
                       (score ? "" : " (grasp " + std::to_string(least->id) + ")")
                 : ""));
  }
  return out;
}

}  // namespace

std::string format_length(double metres) {
  const double a = std::abs(metres);
  if (a == 0) return "0 mm";
  if (a >= 1) return format("%.3g m", metres);
  return format("%.3g mm", metres * 1000);
}

std::vector<std::string> answer_warnings(const WarningInputs& in) {
  std::vector<std::string> out;
  if (!in.info) return out;
  const MeshInfo& info = *in.info;
  const Eigen::Vector3d size = (info.bbox_max - info.bbox_min).cwiseMax(0.0);

  if (in.plan && in.gripper && in.plan->grasps.empty()) out.push_back(plan_no_grasp(in, size));
  if (in.score && in.score->reject != RejectReason::none) {
    std::string why =
        "no grasp: this pose is rejected (" + std::string(to_string(in.score->reject)) + ": ";
    const bool width = in.score->reject == RejectReason::width && in.gripper;
    const double closed = in.score->grasp.width_m;  // > 0: the pads closed, too thin
    if (width && closed > 0)
      why += "the pads close on a part " + format_length(closed) + " thin, " +
             under_the_pads_depth(*in.gripper);
    else
      why += std::string(reject_explanation(in.score->reject)) +
             (width ? " " + stroke(*in.gripper) : "");
    out.push_back(why + ")");
  }
  {
    std::vector<const Grasp*> grasps;
    if (in.plan)
      for (const Grasp& g : in.plan->grasps) grasps.push_back(&g);
    if (in.score && in.score->reject == RejectReason::none) grasps.push_back(&in.score->grasp);
    const auto grip = grip_force_warnings(grasps, in.score != nullptr, in.gripper);
    out.insert(out.end(), grip.begin(), grip.end());
  }

  if (const auto* object = in.figures ? &in.figures->object : nullptr;
      object && *object && !(*object)->center_of_mass_given && (*object)->parts > 1)
    out.push_back("the mesh is " + std::to_string((*object)->parts) +
                  " separate parts: the centre of mass is the volume centroid of them all, as "
                  "of one rigid object; give object.center_of_mass if the part grasped is "
                  "lifted alone");

  const double largest = size.maxCoeff();
  const std::string_view unit = in.unit.empty() ? std::string_view(info.unit) : in.unit;
  if (largest > kLargeObject_m)
    out.push_back("the object is " + format_length(largest) +
                  " across (the largest side of its bounding box), over " +
                  format_length(kLargeObject_m) + ": " + unit_hint(largest, unit));
  else if (largest < kSmallObject_m)
    out.push_back("the object is " + format_length(largest) +
                  " across (the largest side of its bounding box), under " +
                  format_length(kSmallObject_m) + ": " + unit_hint(largest, unit));

  if (in.mesh && in.scene) {
    auto planes = below_planes(*in.mesh, *in.scene);
    out.insert(out.end(), planes.begin(), planes.end());
  }

  if (info.duplicate_faces_dropped > 0)
    out.push_back(std::to_string(info.duplicate_faces_dropped) +
                  (info.duplicate_faces_dropped == 1 ? " face was" : " faces were") +
                  " dropped as copies of another on the same corners (a face written twice, or "
                  "a double-sided mesh's reversed copy)");
  if (info.faces_reoriented > 0)
    out.push_back(std::to_string(info.faces_reoriented) +
                  (info.faces_reoriented == 1 ? " face was" : " faces were") +
                  " reoriented to face outward");
  return out;
}

}  // namespace quadgrasp::api
