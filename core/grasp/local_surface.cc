#include "core/grasp/local_surface.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>

#include "core/segmentation/face_clustering.h"

namespace quadgrasp {

FaceMoments face_moments(const Mesh& mesh) {
  FaceMoments out;
  out.frame = normalized_frame(mesh);
  out.faces.reserve(mesh.faces.size());
  out.centroids.reserve(mesh.faces.size());
  out.normals.reserve(mesh.faces.size());
  std::vector<double> edges;
  edges.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices[f[0]], &b = mesh.vertices[f[1]],
                          &c = mesh.vertices[f[2]];
    out.faces.push_back(triangle_moments(out.frame.to_normalized(a), out.frame.to_normalized(b),
                                         out.frame.to_normalized(c)));
    out.centroids.push_back((a + b + c) / 3);
    out.normals.push_back((b - a).cross(c - a).normalized());
    edges.push_back(std::max({(b - a).norm(), (c - b).norm(), (a - c).norm()}));
  }
  if (!edges.empty()) {
    std::nth_element(edges.begin(), edges.begin() + edges.size() / 2, edges.end());
    out.half_face_size_m = edges[edges.size() / 2] / 2;
  }
  return out;
}

void faces_with_centroid_in_box(const TriangleBvh& bvh, const Eigen::Vector3d& lo,
                                const Eigen::Vector3d& hi, std::vector<int32_t>& out) {
  if (bvh.nodes.empty()) return;
  // Far above the rounding of a centroid at any coordinate a mesh in metres has.
  constexpr double kMargin = 1e-9;
  const Eigen::Vector3d lo_m = lo.array() - kMargin, hi_m = hi.array() + kMargin;
  int32_t stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const TriangleBvh::Node& node = bvh.nodes[stack[--top]];
    bool overlaps = true;
    for (int i = 0; i < 3; ++i)
      overlaps = overlaps && node.hi[i] >= lo_m[i] && node.lo[i] <= hi_m[i];
    if (!overlaps) continue;
    if (node.count > 0) {
      for (int32_t k = node.first; k < node.first + node.count; ++k) {
        const TriangleBvh::Triangle& t = bvh.triangles[k];
        const Eigen::Vector3d c = t.v0 + (t.e1 + t.e2) / 3;
        if ((c.array() >= lo_m.array()).all() && (c.array() <= hi_m.array()).all())
          out.push_back(t.face);
      }
      continue;
    }
    // Inner node: the first child follows it, `first` is the second child.
    const int32_t self = int32_t(&node - bvh.nodes.data());
    if (top + 2 > 128) continue;  // deeper than any tree the builder makes
    stack[top++] = node.first;
    stack[top++] = self + 1;
  }
}

std::optional<LocalFit> fit_faces(const FaceMoments& moments, const std::vector<int32_t>& faces) {
  if (faces.empty()) return std::nullopt;
  QuadricMoments m;
  for (int32_t f : faces) m += moments.faces[f];
  // A flat patch must be a plane: Taubin's answer for it is the squared plane, which
  // never changes sign and so is never entered. Same rule as the segmentation's.
  const PlaneFit plane = fit_plane(m);
  QuadricCoefficients f_N;
  const QuadricFit quadric = faces.size() < 12 ? QuadricFit{} : fit_quadric(m);
  const double scale_sq = moments.frame.scale * moments.frame.scale;
  double mean_sq;
  if (faces.size() < 12 ||
      plane.mean_sq_distance <= std::max(4 * quadric.mean_sq_distance, 1e-12 / scale_sq)) {
    f_N.setZero();
    f_N.segment<3>(6) = plane.R_NF.col(2);
    f_N[9] = -plane.R_NF.col(2).dot(plane.centroid);
    mean_sq = plane.mean_sq_distance;
  } else {
    f_N = quadric.coefficients;
    mean_sq = quadric.mean_sq_distance;
  }
  QuadricCoefficients f_O = to_object_frame(f_N, moments.frame);
  // The sign from a sample of the faces: the fit's gradient against their normals.
  double agreement = 0;
  const size_t stride = std::max<size_t>(1, faces.size() / 16);
  for (size_t k = 0; k < faces.size(); k += stride)
    agreement +=
        gradient(f_O, moments.centroids[faces[k]]).normalized().dot(moments.normals[faces[k]]);
  if (agreement < 0) f_O = -f_O;
  return LocalFit{f_O, std::sqrt(mean_sq) * moments.frame.scale};
}

}  // namespace quadgrasp
