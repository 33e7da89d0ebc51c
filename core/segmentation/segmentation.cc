#include "core/segmentation/segmentation.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <unordered_map>

#include "core/common/errors.h"
#include "core/geometry/quadric_fit.h"

namespace quadgrasp {
namespace {

// Area-weighted outward normal agreement of f's gradient over a cluster's faces.
double outward_agreement(const Mesh& mesh, const std::vector<int32_t>& faces,
                         const QuadricCoefficients& f) {
  double sum = 0;
  for (int32_t i : faces) {
    const auto& F = mesh.faces[i];
    const Eigen::Vector3d &a = mesh.vertices[F[0]], &b = mesh.vertices[F[1]],
                          &c = mesh.vertices[F[2]];
    const Eigen::Vector3d area_normal = 0.5 * (b - a).cross(c - a);
    const Eigen::Vector3d g = gradient(f, (a + b + c) / 3);
    sum += g.normalized().dot(area_normal);
  }
  return sum;
}

// Decide plane or quadric for a finished cluster and fill in its fit and form. The
// coefficients are signed so that f > 0 outside the object (∇f agrees with the
// outward face normals), and a plane's z_C (R_CO row 2) is its outward normal.
void describe_cluster(const Mesh& mesh, const MergeTree& tree, const QuadricMoments& m,
                      const ClusteringOptions& options, Cluster& cluster) {
  const double s = tree.frame.scale;
  cluster.area_m2 = m.area() * s * s;
  std::vector<Eigen::Vector3d> points;
  points.reserve(cluster.vertices.size());
  for (int32_t v : cluster.vertices) points.push_back(mesh.vertices[v]);

  const PlaneFit plane = fit_plane(m);
  const double plane_rms = std::sqrt(plane.mean_sq_distance) * s;
  QuadricFit quadric;
  double quadric_rms = plane_rms;
  const bool small = int32_t(cluster.faces.size()) < options.min_quadric_faces;
  if (!small) {
    quadric = fit_quadric(m);
    quadric_rms = std::sqrt(quadric.mean_sq_distance) * s;
  }
  // A plane unless the quadric is clearly better (a gently curved patch stays curved).
  if (small || plane_rms <= std::max(2.0 * quadric_rms, 1e-6)) {
    Eigen::Matrix3d R_OF = plane.R_NF;  // N is O shifted and scaled: the same directions
    const Eigen::Vector3d c_O = tree.frame.to_object(plane.centroid);
    cluster.coefficients.setZero();
    cluster.coefficients.segment<3>(6) = R_OF.col(2);
    cluster.coefficients[9] = -R_OF.col(2).dot(c_O);
    if (outward_agreement(mesh, cluster.faces, cluster.coefficients) < 0) {
      R_OF.col(2) = -R_OF.col(2), R_OF.col(1) = -R_OF.col(1);  // still right-handed
      cluster.coefficients = -cluster.coefficients;
    }
    cluster.rms_error_m = plane_rms;
    cluster.form = plane_canonical_form(c_O, R_OF, points);
    return;
  }
  cluster.coefficients = to_object_frame(quadric.coefficients, tree.frame);
  if (outward_agreement(mesh, cluster.faces, cluster.coefficients) < 0)
    cluster.coefficients = -cluster.coefficients;
  cluster.rms_error_m = quadric_rms;
  cluster.form = canonical_form(cluster.coefficients, points, quadric_rms);
}

// The root node of every face after the first `cut` merges.
std::vector<int32_t> roots_after(const MergeTree& tree, size_t cut) {
  const int32_t n = tree.face_count;
  std::vector<int32_t> parent(size_t(n) + cut, -1);
  for (size_t i = 0; i < cut; ++i)
    parent[tree.merges[i].a] = parent[tree.merges[i].b] = n + int32_t(i);
  std::vector<int32_t> root_of(parent.size(), -1);
  auto root = [&](int32_t x) {
    int32_t r = x;
    while (parent[r] >= 0 && root_of[r] < 0) r = parent[r];
    const int32_t answer = root_of[r] >= 0 ? root_of[r] : r;
    for (int32_t y = x; y != r; y = parent[y]) root_of[y] = answer;
    root_of[r] = answer;
    return answer;
  };
  std::vector<int32_t> face_root(n);
  for (int32_t f = 0; f < n; ++f) face_root[f] = root(f);
  return face_root;
}

// The cluster id of every face, clusters numbered largest first (ties by root id:
// stable); root_of_cluster receives each cluster's root node.
std::vector<int32_t> number_clusters(const MergeTree& tree, const std::vector<int32_t>& face_root,
                                     std::vector<int32_t>& root_of_cluster) {
  std::unordered_map<int32_t, int32_t> slot;
  std::vector<int32_t> roots;
  std::vector<int32_t> face_slot(face_root.size());
  for (size_t f = 0; f < face_root.size(); ++f) {
    auto [it, inserted] = slot.try_emplace(face_root[f], int32_t(roots.size()));
    if (inserted) roots.push_back(face_root[f]);
    face_slot[f] = it->second;
  }
  std::vector<int32_t> order(roots.size());
  for (size_t i = 0; i < order.size(); ++i) order[i] = int32_t(i);
  std::sort(order.begin(), order.end(), [&](int32_t x, int32_t y) {
    const int32_t fx = tree.node_faces[roots[x]], fy = tree.node_faces[roots[y]];
    return fx != fy ? fx > fy : roots[x] < roots[y];
  });
  std::vector<int32_t> id_of_slot(roots.size());
  root_of_cluster.resize(roots.size());
  for (size_t i = 0; i < order.size(); ++i) {
    id_of_slot[order[i]] = int32_t(i);
    root_of_cluster[i] = roots[order[i]];
  }
  std::vector<int32_t> cluster_of_face(face_root.size());
  for (size_t f = 0; f < face_root.size(); ++f) cluster_of_face[f] = id_of_slot[face_slot[f]];
  return cluster_of_face;
}

// The vertices every pair of touching clusters shares, sorted by (a, b).
std::vector<ClusterBoundary> cluster_boundaries(const MergeTree& tree,
                                                const std::vector<int32_t>& cluster_of_face) {
  std::unordered_map<uint64_t, std::vector<int32_t>> shared;
  for (const auto& e : tree.edges) {
    if (e.f1 < 0) continue;
    int32_t a = cluster_of_face[e.f0], b = cluster_of_face[e.f1];
    if (a == b) continue;
    if (a > b) std::swap(a, b);
    auto& v = shared[(uint64_t(a) << 32) | uint32_t(b)];
    v.push_back(e.v0);
    v.push_back(e.v1);
  }
  std::vector<ClusterBoundary> boundaries;
  boundaries.reserve(shared.size());
  for (auto& [key, vertices] : shared) {
    std::sort(vertices.begin(), vertices.end());
    vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
    boundaries.push_back({int32_t(key >> 32), int32_t(key & 0xffffffffu), std::move(vertices)});
  }
  std::sort(boundaries.begin(), boundaries.end(),
            [](const ClusterBoundary& x, const ClusterBoundary& y) {
              return x.a != y.a ? x.a < y.a : x.b < y.b;
            });
  return boundaries;
}

}  // namespace

SegmentationLevel cut_level(const Mesh& mesh, const MergeTree& tree, double max_error_m,
                            const ClusteringOptions& options) {
  const auto level_cut = std::find_if(tree.cuts.begin(), tree.cuts.end(), [&](const LevelCut& c) {
    return c.max_error_m == max_error_m;
  });
  if (level_cut == tree.cuts.end())
    throw std::logic_error(
        "cut_level: the merge tree was not built with this level in level_errors_m");
  std::vector<int32_t> root_of_cluster;
  const std::vector<int32_t> cluster_of_face =
      number_clusters(tree, roots_after(tree, level_cut->merges), root_of_cluster);

  SegmentationLevel level;
  level.max_error_m = max_error_m;
  level.clusters.resize(root_of_cluster.size());
  // The lists at their sizes (the cache keeps them: no room to spare).
  std::vector<int32_t> faces_of(level.clusters.size(), 0);
  for (int32_t f = 0; f < tree.face_count; ++f) ++faces_of[cluster_of_face[f]];
  for (size_t id = 0; id < level.clusters.size(); ++id)
    level.clusters[id].faces.reserve(faces_of[id]);
  for (int32_t f = 0; f < tree.face_count; ++f)
    level.clusters[cluster_of_face[f]].faces.push_back(f);
  std::vector<int32_t> vertex_mark(mesh.vertices.size(), -1);
  for (size_t id = 0; id < level.clusters.size(); ++id) {
    Cluster& c = level.clusters[id];
    c.id = int32_t(id);
    for (int32_t f : c.faces)
      for (int32_t v : mesh.faces[f])
        if (vertex_mark[v] != int32_t(id)) vertex_mark[v] = int32_t(id), c.vertices.push_back(v);
    std::sort(c.vertices.begin(), c.vertices.end());
    c.vertices.shrink_to_fit();
    describe_cluster(mesh, tree, level_cut->moments.at(root_of_cluster[id]), options, c);
  }
  level.boundaries = cluster_boundaries(tree, cluster_of_face);
  return level;
}

Segmentation segment(const Mesh& mesh, const SegmentationOptions& options, const Deadline& deadline,
                     ThreadPool* pool, const std::function<void()>& merging_starts) {
  if (options.levels_m.empty())
    throw InputError(InputErrorKind::invalid_argument,
                     "levels: at least one error threshold is needed");
  for (double t : options.levels_m)
    if (!(t > 0) || !std::isfinite(t) || t > 1.0)
      throw InputError(InputErrorKind::invalid_argument,
                       "levels: each threshold must be a positive number of metres up to 1");
  std::vector<double> levels = options.levels_m;
  std::sort(levels.begin(), levels.end());
  levels.erase(std::unique(levels.begin(), levels.end()), levels.end());

  ClusteringOptions clustering = options.clustering;
  clustering.max_error_m = levels.back();
  clustering.level_errors_m = levels;
  const MergeTree tree = build_merge_tree(mesh, clustering, deadline, pool, merging_starts);
  Segmentation result;
  result.merges = tree.merges.size();
  result.fits = tree.fits;
  // The levels are independent cuts of one tree: one per pool job (cut_level() reads
  // the mesh and the tree only), each the same as cut alone.
  result.levels.resize(levels.size());
  parallel_for(pool, levels.size(), [&](size_t k) {
    deadline.check();
    result.levels[k] = cut_level(mesh, tree, levels[k], clustering);
  });
  return result;
}

}  // namespace quadgrasp
