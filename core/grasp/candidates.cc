#include "core/grasp/candidates.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <optional>
#include <tuple>
#include <utility>
#include <vector>

#include <Eigen/Eigenvalues>

#include "core/geometry/outline_rectangle.h"

namespace quadgrasp {

std::string_view to_string(GraspSourceType type) {
  switch (type) {
    case GraspSourceType::ellipsoid:
      return "ellipsoid";
    case GraspSourceType::elliptic_cylinder:
      return "elliptic_cylinder";
    case GraspSourceType::one_sheet_hyperboloid:
      return "one_sheet_hyperboloid";
    case GraspSourceType::constriction:
      return "constriction";
    case GraspSourceType::plane_pair:
      return "plane_pair";
    case GraspSourceType::tapered:
      return "tapered";
  }
  return "ellipsoid";
}

Eigen::Isometry3d grasp_pose(const Eigen::Vector3d& p_OT, const Eigen::Vector3d& approach_O,
                             const Eigen::Vector3d& closing_O) {
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d z = approach_O.normalized();
  const Eigen::Vector3d x = (closing_O - closing_O.dot(z) * z).normalized();
  X_OG.linear().col(0) = x;
  X_OG.linear().col(1) = z.cross(x);
  X_OG.linear().col(2) = z;
  X_OG.translation() = p_OT;
  return X_OG;
}

namespace {

Eigen::Vector3d axis(const CanonicalForm& form, int i) {
  return form.R_CO.row(i).transpose();
}

// Centre of the bounded cluster: the middle of its canonical extent.
Eigen::Vector3d extent_center(const CanonicalForm& form) {
  return form.center + form.R_CO.transpose() * (0.5 * (form.extent_min + form.extent_max));
}

// Approach ±a or ±b, closing ± the other: 8 poses at p.
void add_perpendicular_pairs(std::vector<GraspCandidate>& out, const GraspSource& source,
                             const Eigen::Vector3d& p, const Eigen::Vector3d& a,
                             const Eigen::Vector3d& b) {
  for (const auto& [approach, closing] : {std::pair{a, b}, std::pair{b, a}})
    for (double sa : {1.0, -1.0})
      for (double sc : {1.0, -1.0})
        out.push_back({source, grasp_pose(p, sa * approach, sc * closing)});
}

void ellipsoid_candidates(std::vector<GraspCandidate>& out, const GraspSource& source,
                          const Cluster& c) {
  const Eigen::Vector3d p = extent_center(c.form);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      if (j == i) continue;
      for (double sa : {1.0, -1.0})
        for (double sc : {1.0, -1.0})
          out.push_back({source, grasp_pose(p, sa * axis(c.form, i), sc * axis(c.form, j))});
    }
}

// A cylinder shorter than the pad is wide (a bottle cap, a puck) is also approached
// along its axis, closing across it: approached from the side, the pad overhangs both
// its ends, into the table it stands on.
void cylinder_candidates(std::vector<GraspCandidate>& out, const GraspSource& source,
                         const Cluster& c, const GripperParams& g) {
  const double l = c.form.extent_max[2] - c.form.extent_min[2];
  const Eigen::Vector3d middle = extent_center(c.form);
  for (double t : {0.0, 0.25, -0.25})
    add_perpendicular_pairs(out, source, middle + t * l * axis(c.form, 2), axis(c.form, 0),
                            axis(c.form, 1));
  if (!(l < g.pad_width)) return;
  for (int closing : {0, 1})
    for (double sa : {1.0, -1.0})
      for (double sc : {1.0, -1.0})
        out.push_back(
            {source, grasp_pose(middle, sa * axis(c.form, 2), sc * axis(c.form, closing))});
}

// Whether a hyperboloid cluster holds its waist: then it is a constriction.
bool waist_inside(const Cluster& c) {
  return c.form.extent_min[2] < 0 && c.form.extent_max[2] > 0;
}

void hyperboloid_candidates(std::vector<GraspCandidate>& out, const GraspSource& source,
                            const Cluster& c) {
  add_perpendicular_pairs(out, source, c.form.center, axis(c.form, 0), axis(c.form, 1));
}

// A tapered cluster's axis (object frame, metres): the middle of the axis over the
// cluster, the axis, its length over the cluster and the section's two axes there, the
// larger radius first.
struct TaperedAxis {
  Eigen::Vector3d middle, axis, a, b;
  double length;
};

// A cluster whose quadric is tapered: the matrix of its quadratic terms has one
// eigenvalue of the other sign than the other two, every section of the cluster across
// that eigenvector is an ellipse, and the centre (a cone's apex, a hyperboloid's
// centre) lies beyond the cluster. That is an "other" that is an elliptic cone (fitted
// exactly to a cup's or a tumbler's side) or a hyperboloid of two sheets, or a
// hyperboloid of one sheet without its waist (the same side with noise: a scan, or a
// mesh far from the origin).
// In the eigenvectors' coordinates u about the vertices' mean, f = Σ λᵢuᵢ² + βᵢuᵢ +
// f(mean). The axis is the line through the sections' centres, uᵢ = −βᵢ/(2λᵢ) for the
// two others; along it the section at u_k = s is Σ λᵢ(uᵢ − uᵢ⁰)² = −F(s) with
// F(s) = λ_k s² + β_k s + f(mean) − Σ βᵢ²/(4λᵢ): an ellipse where λᵢF(s) < 0.
// generate_candidates() asks it of those two types only.
std::optional<TaperedAxis> tapered_axis(const Mesh& mesh, const Cluster& c) {
  if (c.vertices.empty()) return std::nullopt;
  const Eigen::Matrix3d A = quadratic_part(c.coefficients);
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(A);
  const Eigen::Vector3d lambda = es.eigenvalues();  // increasing
  const Eigen::Matrix3d R = es.eigenvectors();
  int k;
  if (lambda[0] < 0 && lambda[1] > 0)
    k = 0;
  else if (lambda[1] < 0 && lambda[2] > 0)
    k = 2;
  else
    return std::nullopt;
  const int i = k == 0 ? 1 : 0, j = k == 2 ? 1 : 2;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int32_t v : c.vertices) mean += mesh.vertices[v];
  mean /= double(c.vertices.size());
  const Eigen::Vector3d beta = R.transpose() * (2.0 * A * mean + c.coefficients.segment<3>(6));
  double lo = 1e300, hi = -1e300;
  for (int32_t v : c.vertices) {
    const double s = R.col(k).dot(mesh.vertices[v] - mean);
    lo = std::min(lo, s), hi = std::max(hi, s);
  }
  const double f0 = evaluate(c.coefficients, mean) - beta[i] * beta[i] / (4 * lambda[i]) -
                    beta[j] * beta[j] / (4 * lambda[j]);
  const auto F = [&](double s) { return lambda[k] * s * s + beta[k] * s + f0; };
  const double apex = -beta[k] / (2 * lambda[k]);
  if (!(lambda[i] * F(lo) < 0 && lambda[i] * F(hi) < 0 && (lo - apex) * (hi - apex) > 0))
    return std::nullopt;
  Eigen::Vector3d u = Eigen::Vector3d::Zero();
  u[i] = -beta[i] / (2 * lambda[i]), u[j] = -beta[j] / (2 * lambda[j]), u[k] = (lo + hi) / 2;
  const Eigen::Vector3d middle = mean + R * u;
  if (!middle.allFinite()) return std::nullopt;
  // The larger radius has the smaller |λ|.
  const bool i_larger = std::abs(lambda[i]) <= std::abs(lambda[j]);
  return TaperedAxis{middle, R.col(k), R.col(i_larger ? i : j), R.col(i_larger ? j : i), hi - lo};
}

// On the axis at the middle and ±l/4, approach and closing across it, as a cylinder's.
void tapered_candidates(std::vector<GraspCandidate>& out, const GraspSource& source,
                        const TaperedAxis& t) {
  for (double s : {0.0, 0.25, -0.25})
    add_perpendicular_pairs(out, source, t.middle + s * t.length * t.axis, t.a, t.b);
}

bool is_quadric(QuadricType t) {
  return t == QuadricType::ellipsoid || t == QuadricType::elliptic_cylinder ||
         t == QuadricType::one_sheet_hyperboloid;
}

void constriction_candidates(std::vector<GraspCandidate>& out, const Mesh& mesh,
                             const SegmentationLevel& level, int level_index,
                             const ClusterBoundary& boundary, const GripperParams& g) {
  const Cluster& a = level.clusters[boundary.a];
  const Cluster& b = level.clusters[boundary.b];
  if (!is_quadric(a.form.type) || !is_quadric(b.form.type)) return;
  std::vector<Eigen::Vector3d> points;
  points.reserve(boundary.vertices.size());
  for (int32_t v : boundary.vertices) points.push_back(mesh.vertices[v]);
  const auto ccp = fit_common_cutting_plane(points);
  if (!ccp) return;
  // Which side of the CCP each cluster lies on, from its vertices' mean.
  Eigen::Vector3d mean_a = Eigen::Vector3d::Zero();
  for (int32_t v : a.vertices) mean_a += mesh.vertices[v];
  mean_a /= double(a.vertices.size());
  const int a_side = (mean_a - ccp->point).dot(ccp->normal) >= 0 ? 1 : -1;
  const ConstrictionCheck check =
      check_constriction(a.coefficients, b.coefficients, *ccp, a_side, g.pad_width / 2);
  if (!check.constriction) return;
  GraspSource source{GraspSourceType::constriction,
                     level_index,
                     {a.id, b.id},
                     Plane{ccp->point, a_side * ccp->normal}};
  for (const PlaneSection* s : {&check.section_a, &check.section_b})
    add_perpendicular_pairs(out, source, s->center, s->axis_major, s->axis_minor);
}

// A plane's in-plane axes for its poses: its form's, unless those are arbitrary (its
// vertices spread as much every way in the plane, within 10 %: a square face, whose form
// axes are often its diagonals) and the rectangle around the vertices along them has
// over 1 % more area than the smallest one: then that rectangle's sides, the form's
// turned by at most 45° about its normal. Elsewhere the form's axes stay: on irregular
// outlines neither choice holds better (assimp's spider: +6 % on one plane pair, −7 %
// robust on another).
std::pair<Eigen::Vector3d, Eigen::Vector3d> plane_axes(const Mesh& mesh, const Cluster& c) {
  const Eigen::Vector3d u = axis(c.form, 0), v = axis(c.form, 1);
  std::vector<Eigen::Vector2d> points;
  points.reserve(c.vertices.size());
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  for (int32_t vi : c.vertices) {
    const Eigen::Vector3d d = mesh.vertices[vi] - c.form.center;
    points.emplace_back(d.dot(u), d.dot(v));
    sum += points.back();
  }
  if (points.size() < 3) return {u, v};
  const Eigen::Vector2d mean = sum / double(points.size());
  Eigen::Matrix2d scatter = Eigen::Matrix2d::Zero();
  for (const Eigen::Vector2d& q : points) scatter += (q - mean) * (q - mean).transpose();
  const Eigen::Vector2d spread =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d>(scatter,
                                                     Eigen::EigenvaluesOnly)
          .eigenvalues();  // ascending
  if (!(spread[0] > 0.9 * spread[1])) return {u, v};
  const std::optional<OutlineRectangle> r = outline_rectangle(points);
  if (!r || !(r->area < 0.99 * r->axis_area)) return {u, v};
  const double cos_a = std::cos(r->angle), sin_a = std::sin(r->angle);
  return {cos_a * u + sin_a * v, cos_a * v - sin_a * u};
}

// A plane that can carry a pad, with what the pair search reads.
struct PlaneEntry {
  const Cluster* cluster;
  Eigen::Vector3d u, v, n;  // in-plane axes (plane_axes()) and outward normal, in O
  // √2 times the largest distance of a vertex from the centre (metres), grown by more
  // than the rounding of the search's distances (relative to the centre's distance from O).
  double reach;
};

// Where a plane pair is grasped: the centre of the overlap on the mid-plane (object
// frame, metres) and the overlap's half-sides along p's plane axes u and v (metres).
struct PairOverlap {
  Eigen::Vector3d p_OT;
  double half[2];
};

// The overlap of a plane pair, p's side first, or none: the two face each other across
// the object (outward normals apart, a gap the stroke spans) and their projections on
// p's plane overlap by a quarter pad's width both ways.
std::optional<PairOverlap> plane_pair_overlap(const Mesh& mesh, const PlaneEntry& pe,
                                              const PlaneEntry& qe, const GripperParams& g) {
  const Cluster &p = *pe.cluster, &q = *qe.cluster;
  const Eigen::Vector3d& n_p = pe.n;
  // The object lies between them: each outward normal points away from the other.
  const double gap = (p.form.center - q.form.center).dot(n_p);
  if (!(gap > 0) || gap > g.max_opening) return std::nullopt;
  // Overlap of the two clusters projected on p's plane axes.
  const Eigen::Vector3d &u = pe.u, &v = pe.v;
  double lo[2] = {-1e300, -1e300}, hi[2] = {1e300, 1e300};
  for (const Cluster* c : {&p, &q}) {
    double clo[2] = {1e300, 1e300}, chi[2] = {-1e300, -1e300};
    for (int32_t vi : c->vertices) {
      const Eigen::Vector3d d = mesh.vertices[vi] - p.form.center;
      const double s[2] = {d.dot(u), d.dot(v)};
      for (int k = 0; k < 2; ++k) clo[k] = std::min(clo[k], s[k]), chi[k] = std::max(chi[k], s[k]);
    }
    for (int k = 0; k < 2; ++k) lo[k] = std::max(lo[k], clo[k]), hi[k] = std::min(hi[k], chi[k]);
  }
  const double overlap = kPadShare * g.pad_width;
  if (hi[0] - lo[0] < overlap || hi[1] - lo[1] < overlap) return std::nullopt;
  return PairOverlap{
      p.form.center - 0.5 * gap * n_p + 0.5 * (lo[0] + hi[0]) * u + 0.5 * (lo[1] + hi[1]) * v,
      {0.5 * (hi[0] - lo[0]), 0.5 * (hi[1] - lo[1])}};
}

// Facing planes, each side of the object, a pad on each. A CAD model can have tens of
// thousands of planes (45k a level on assimp's 2CylinderEngine read in metres), so not
// every pair is tried: a pair needs its projections to overlap (each centre offset
// along an in-plane axis at most the sum of the radii R) and a gap of at most
// max_opening, so |c_p − c_q| ≤ √2 (R_p + R_q) + max_opening; the pairs that close are
// found by a sweep over the centres' x. The candidates come in the order of trying
// every pair (by cluster order, the lower id first), whatever order the sweep finds them in.
void plane_pair_candidates(std::vector<GraspCandidate>& out, const Mesh& mesh,
                           const SegmentationLevel& level, int level_index, const GripperParams& g,
                           const Deadline& deadline) {
  const double cos_facing = std::cos(10.0 * std::numbers::pi / 180.0);
  std::vector<PlaneEntry> planes;
  for (const Cluster& c : level.clusters) {
    if (c.form.type != QuadricType::plane || !cluster_can_hold_a_pad(c, g)) continue;
    // A plane without a finite centre fails the pair test's gap anyway (NaN); left
    // out, it cannot make the sweep's sort meet a NaN.
    if (!c.form.center.allFinite()) continue;
    double r2 = 0;
    for (int32_t vi : c.vertices)
      r2 = std::max(r2, (mesh.vertices[vi] - c.form.center).squaredNorm());
    const double slack = 1e-9 * (c.form.center.norm() + std::sqrt(r2) + g.max_opening) + 1e-12;
    const auto [u, v] = plane_axes(mesh, c);
    planes.push_back({&c, u, v, axis(c.form, 2), std::sqrt(2 * r2) + slack});
  }
  const double half_gap = g.max_opening / 2;
  const auto lo = [&](uint32_t i) {
    return planes[i].cluster->form.center.x() - planes[i].reach - half_gap;
  };
  const auto hi = [&](uint32_t i) {
    return planes[i].cluster->form.center.x() + planes[i].reach + half_gap;
  };
  std::vector<uint32_t> order(planes.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = uint32_t(i);
  std::sort(order.begin(), order.end(), [&](uint32_t a, uint32_t b) { return lo(a) < lo(b); });
  struct Found {
    uint32_t p, q;  // indices into planes, p's id the lower
    PairOverlap overlap;
  };
  std::vector<Found> found;
  std::vector<uint32_t> active;  // the planes whose x interval reaches the sweep
  for (size_t k = 0; k < order.size(); ++k) {
    if ((k & 15) == 0) deadline.check();
    const uint32_t b = order[k];
    const double start = lo(b);
    std::erase_if(active, [&](uint32_t a) { return hi(a) < start; });
    for (uint32_t a : active) {
      if (planes[a].n.dot(planes[b].n) > -cos_facing) continue;
      const double reach = planes[a].reach + planes[b].reach + 2 * half_gap;
      if ((planes[a].cluster->form.center - planes[b].cluster->form.center).squaredNorm() >
          reach * reach)
        continue;
      const bool a_first = planes[a].cluster->id < planes[b].cluster->id;
      const uint32_t p = a_first ? a : b, q = a_first ? b : a;
      if (const auto overlap = plane_pair_overlap(mesh, planes[p], planes[q], g))
        found.push_back({p, q, *overlap});
    }
    active.push_back(b);
  }
  std::sort(found.begin(), found.end(),
            [](const Found& x, const Found& y) { return std::tie(x.p, x.q) < std::tie(y.p, y.q); });
  for (const Found& f : found) {
    const Cluster &p = *planes[f.p].cluster, &q = *planes[f.q].cluster;
    const Eigen::Vector3d &u = planes[f.p].u, &v = planes[f.p].v, &n_p = planes[f.p].n;
    const GraspSource source{GraspSourceType::plane_pair, level_index, {p.id, q.id}, std::nullopt};
    const Eigen::Vector3d& centre = f.overlap.p_OT;
    for (const Eigen::Vector3d& approach : {u, v})
      for (double sa : {1.0, -1.0})
        for (double sc : {1.0, -1.0})
          out.push_back({source, grasp_pose(centre, sa * approach, sc * n_p)});
    // An overlap whose centre the fingers cannot reach from any of its edges, even
    // backed off by a pad length (a cereal box's broad sides, a tray, a plate), is also
    // held at its edges: the fingers in as far as they go, the palm `clearance` short
    // of the edge. (Where the centre can be reached from one side, as a long rod's can,
    // the centre's poses are enough.)
    const double reach = g.finger_length + g.pad_length / 2;
    const double depth = g.finger_length - g.pad_length / 2 - g.clearance;
    if (!(f.overlap.half[0] > reach && f.overlap.half[1] > reach) || !(depth > g.pad_length / 2))
      continue;
    for (int side = 0; side < 2; ++side) {
      const Eigen::Vector3d approach = side == 0 ? u : v;
      const double in_from_centre = f.overlap.half[side] - depth;
      for (double sa : {1.0, -1.0})
        for (double sc : {1.0, -1.0})
          out.push_back({source, grasp_pose(centre - in_from_centre * sa * approach, sa * approach,
                                            sc * n_p)});
    }
  }
}

}  // namespace

double cluster_width(const Cluster& c) {
  Eigen::Vector3d extent = c.form.extent_max - c.form.extent_min;
  std::sort(extent.data(), extent.data() + 3);
  return extent[1];
}

bool cluster_can_hold_a_pad(const Cluster& c, const GripperParams& g) {
  return c.area_m2 >= kPadShare * g.pad_width * g.pad_width &&
         cluster_width(c) >= kPadShare * g.pad_width;
}

bool same_grasp_pose(const Eigen::Isometry3d& a, const Eigen::Isometry3d& b) {
  const double cos5 = std::cos(5.0 * std::numbers::pi / 180.0);
  return (a.translation() - b.translation()).norm() <= 1e-3 &&
         a.linear().col(2).dot(b.linear().col(2)) > cos5 &&
         std::abs(a.linear().col(0).dot(b.linear().col(0))) > cos5;
}

CandidateSet generate_candidates(const Mesh& mesh, const Segmentation& segmentation,
                                 const GripperParams& gripper, const Deadline& deadline) {
  std::vector<GraspCandidate> all;
  for (size_t li = 0; li < segmentation.levels.size(); ++li) {
    const SegmentationLevel& level = segmentation.levels[li];
    for (const Cluster& c : level.clusters) {
      if (!cluster_can_hold_a_pad(c, gripper)) continue;
      const GraspSource source{GraspSourceType::ellipsoid, int(li), {c.id}, std::nullopt};
      switch (c.form.type) {
        case QuadricType::ellipsoid:
          ellipsoid_candidates(all, source, c);
          break;
        case QuadricType::elliptic_cylinder:
          cylinder_candidates(
              all, {GraspSourceType::elliptic_cylinder, int(li), {c.id}, std::nullopt}, c, gripper);
          break;
        case QuadricType::one_sheet_hyperboloid:
          if (waist_inside(c)) {
            hyperboloid_candidates(
                all, {GraspSourceType::one_sheet_hyperboloid, int(li), {c.id}, std::nullopt}, c);
            break;
          }
          [[fallthrough]];  // no waist: a flaring side, a taper
        case QuadricType::other:
          if (const auto axis = tapered_axis(mesh, c))
            tapered_candidates(all, {GraspSourceType::tapered, int(li), {c.id}, std::nullopt},
                               *axis);
          break;
        default:
          break;
      }
    }
    for (const ClusterBoundary& b : level.boundaries) {
      if (!cluster_can_hold_a_pad(level.clusters[b.a], gripper) ||
          !cluster_can_hold_a_pad(level.clusters[b.b], gripper))
        continue;
      constriction_candidates(all, mesh, level, int(li), b, gripper);
    }
    plane_pair_candidates(all, mesh, level, int(li), gripper, deadline);
  }
  // Repeats: keep the first (the finest level's) of each. A repeat has the same source
  // type and pose, and its target is the same surface: some face of one's target
  // clusters lies in the other's (one surface's clusters at two levels share faces; a
  // tube's inner and outer walls, coaxial cylinders, share none). Candidates sorted by
  // their TCP's x are only compared within 1 mm of it.
  const auto same_surface = [&](const GraspSource& a, const GraspSource& b) {
    for (int32_t ca : a.clusters)
      for (int32_t f : segmentation.levels[a.level].clusters[ca].faces)
        for (int32_t cb : b.clusters) {
          const std::vector<int32_t>& faces = segmentation.levels[b.level].clusters[cb].faces;
          if (std::binary_search(faces.begin(), faces.end(), f)) return true;  // sorted
        }
    return false;
  };
  CandidateSet set;
  std::vector<size_t> order(all.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](size_t a, size_t b) {
    return all[a].X_OG.translation().x() < all[b].X_OG.translation().x();
  });
  std::vector<char> repeat(all.size(), 0);
  for (size_t i = 0; i < order.size(); ++i)
    for (size_t j = i + 1; j < order.size(); ++j) {
      const GraspCandidate &a = all[order[i]], &b = all[order[j]];
      if (b.X_OG.translation().x() - a.X_OG.translation().x() > 1e-3) break;
      if (a.source.type != b.source.type || !same_grasp_pose(a.X_OG, b.X_OG) ||
          !same_surface(a.source, b.source))
        continue;
      repeat[std::max(order[i], order[j])] = 1;  // the later one: coarser level
    }
  for (size_t i = 0; i < all.size(); ++i) {
    if (repeat[i])
      ++set.duplicates;
    else
      set.candidates.push_back(std::move(all[i]));
  }
  return set;
}

}  // namespace quadgrasp
