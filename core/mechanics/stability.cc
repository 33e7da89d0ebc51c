#include "core/mechanics/stability.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <numbers>

extern "C" {
#include <libqhull_r/qhull_ra.h>
}

namespace quadgrasp {

double stability_index(double friction, double e_n1_m, double e_n2_m) {
  return friction * (e_n1_m + e_n2_m);
}

namespace {

// Evenly spread unit vectors (Fibonacci lattice on the sphere).
std::vector<Eigen::Vector3d> sphere_directions(int n) {
  std::vector<Eigen::Vector3d> out;
  const double golden = std::numbers::pi * (3.0 - std::sqrt(5.0));
  for (int i = 0; i < n; ++i) {
    const double z = 1 - (2.0 * i + 1) / n, r = std::sqrt(std::max(0.0, 1 - z * z));
    out.push_back({r * std::cos(golden * i), r * std::sin(golden * i), z});
  }
  return out;
}

FILE* null_stream() {
  static FILE* f = std::fopen("/dev/null", "w");
  return f;
}

}  // namespace

double ferrari_canny_epsilon(const std::vector<SoftContact>& contacts, double friction,
                             const Eigen::Vector3d& p_OOcm, double torque_scale_m, int edges) {
  if (contacts.empty() || !(torque_scale_m > 0)) return 0;
  const auto directions = sphere_directions(edges);
  std::vector<double> points;
  points.reserve(contacts.size() * edges * 6);
  for (const SoftContact& c : contacts) {
    const Eigen::Vector3d n = c.push_direction_O.normalized(), t1 = n.unitOrthogonal(),
                          t2 = n.cross(t1);
    const Eigen::Vector3d r = c.p_OC - p_OOcm;
    for (const Eigen::Vector3d& d : directions) {
      const Eigen::Vector3d f = n + friction * (d.x() * t1 + d.y() * t2);
      const Eigen::Vector3d tau = r.cross(f) + friction * c.e_n_m * d.z() * n;
      const Eigen::Vector3d tau_scaled = tau / torque_scale_m;
      if (!f.allFinite() || !tau_scaled.allFinite()) return 0;  // no hull of non-numbers
      points.insert(points.end(),
                    {f.x(), f.y(), f.z(), tau_scaled.x(), tau_scaled.y(), tau_scaled.z()});
    }
  }
  qhT qh_storage;
  qhT* qh = &qh_storage;
  QHULL_LIB_CHECK
  qh_zero(qh, null_stream());
  // Without pre-merging (Q0) qhull is 4× faster here (0.18 against 0.72 ms); should it
  // hit a precision problem, it is run again with its default, robust merging.
  char fast[] = "qhull Qt Q0", robust[] = "qhull Qt";
  int status = qh_new_qhull(qh, 6, int(points.size() / 6), points.data(), False, fast, nullptr,
                            null_stream());
  if (status != 0) {
    qh_freeqhull(qh, !qh_ALL);
    int curlong, totlong;
    qh_memfreeshort(qh, &curlong, &totlong);
    qh_zero(qh, null_stream());
    status = qh_new_qhull(qh, 6, int(points.size() / 6), points.data(), False, robust, nullptr,
                          null_stream());
  }
  double epsilon = 0;
  if (status == 0) {
    epsilon = 1e300;
    facetT* facet;
    FORALLfacets {
      // Hyperplane normal·x + offset = 0 with the normal pointing out: the origin is
      // inside when every offset is negative, at distance -offset from the facet.
      epsilon = std::min(epsilon, -facet->offset);
    }
    if (!(epsilon > 0) || epsilon > 1e299) epsilon = 0;
  }
  qh_freeqhull(qh, !qh_ALL);
  int curlong, totlong;
  qh_memfreeshort(qh, &curlong, &totlong);
  return epsilon;
}

namespace {

// Every directed edge used once, and its reverse once: each undirected edge has exactly
// two faces, traversing it in opposite directions. So, with each edge a 64-bit key and
// both lists sorted (two sorts of integers instead of a binary search per edge), one
// merge pass finds the directed edges that break it: used more than once, or whose
// reverse no face uses. None of them (and a face at all): closed. Otherwise they are
// counted, and the first (in key order: the same one on every run) kept.
struct EdgeCheck {
  bool closed = false;
  size_t open = 0;
  int32_t from = -1, to = -1;  // an open edge's vertices
};
EdgeCheck check_edges(const Mesh& mesh) {
  EdgeCheck out;
  if (mesh.faces.empty()) return out;
  std::vector<uint64_t> directed, reversed;
  directed.reserve(3 * mesh.faces.size());
  reversed.reserve(3 * mesh.faces.size());
  auto key = [](int32_t from, int32_t to) {
    return uint64_t(uint32_t(from)) << 32 | uint64_t(uint32_t(to));
  };
  for (const Face& f : mesh.faces)
    for (int i = 0; i < 3; ++i) {
      directed.push_back(key(f[i], f[(i + 1) % 3]));
      reversed.push_back(key(f[(i + 1) % 3], f[i]));
    }
  std::sort(directed.begin(), directed.end());
  std::sort(reversed.begin(), reversed.end());
  for (size_t i = 0, j = 0; i < directed.size(); ++i) {
    const bool repeat = i > 0 && directed[i] == directed[i - 1];
    while (j < reversed.size() && reversed[j] < directed[i]) ++j;
    const bool unmatched = j == reversed.size() || reversed[j] != directed[i];
    if (!repeat && !unmatched) continue;
    if (out.open++ == 0)
      out.from = int32_t(directed[i] >> 32), out.to = int32_t(directed[i] & 0xffffffff);
  }
  // No repeat and every edge's reverse used: the two lists are the same set.
  out.closed = out.open == 0;
  return out;
}

// The pieces of the mesh: faces joined through shared vertices (union-find over the
// vertices, each face joining its three).
size_t count_parts(const Mesh& mesh) {
  std::vector<int32_t> parent(mesh.vertices.size());
  for (size_t i = 0; i < parent.size(); ++i) parent[i] = static_cast<int32_t>(i);
  const auto root = [&](int32_t v) {
    while (parent[v] != v) v = parent[v] = parent[parent[v]];
    return v;
  };
  std::vector<char> used(mesh.vertices.size(), 0);
  for (const Face& f : mesh.faces)
    for (int k = 0; k < 3; ++k) {
      used[f[k]] = 1;
      const int32_t a = root(f[k]), b = root(f[(k + 1) % 3]);
      if (a != b) parent[std::max(a, b)] = std::min(a, b);
    }
  size_t parts = 0;
  for (size_t v = 0; v < parent.size(); ++v) parts += used[v] && root(int32_t(v)) == int32_t(v);
  return parts;
}

}  // namespace

MassProperties mass_properties(const Mesh& mesh) {
  MassProperties out;
  if (mesh.vertices.empty()) return out;
  // Sum the signed tetrahedra about a point of the mesh (its bounding box's centre), not
  // about the origin: a 20 cm object 1 km from the origin has tetrahedra of ~1e9 m³
  // that cancel to its ~1e-3 m³, losing all but a few digits (its centroid moved by
  // centimetres, and epsilon with it). About the box's centre each term is of the
  // object's own size, so the centroid is as exact wherever the object sits.
  Eigen::Vector3d lo = mesh.vertices.front(), hi = lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  const Eigen::Vector3d p_OR = (lo + hi) / 2;  // the reference point R
  double volume = 0, area = 0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero(),
                  area_moment = Eigen::Vector3d::Zero();  // about R
  for (const Face& f : mesh.faces) {
    const Eigen::Vector3d a = mesh.vertices[f[0]] - p_OR, b = mesh.vertices[f[1]] - p_OR,
                          c = mesh.vertices[f[2]] - p_OR;
    const double v = a.dot(b.cross(c)) / 6.0;  // signed tetrahedron with R
    volume += v;
    moment += v * (a + b + c) / 4.0;
    const double t = 0.5 * (b - a).cross(c - a).norm();
    area += t;
    area_moment += t * (a + b + c) / 3.0;
  }
  Eigen::Vector3d p_ROcm = Eigen::Vector3d::Zero();
  if (std::abs(volume) > 1e-12 * std::pow(std::max(area, 1e-30), 1.5))
    p_ROcm = moment / volume;
  else if (area > 0)
    p_ROcm = area_moment / area;
  out.p_OOcm = p_OR + p_ROcm;
  out.volume_m3 = std::abs(volume);
  const EdgeCheck edges = check_edges(mesh);
  out.closed = edges.closed;
  out.open_edges = edges.open;
  if (edges.from >= 0) out.an_open_edge = {mesh.vertices[edges.from], mesh.vertices[edges.to]};
  out.parts = count_parts(mesh);
  for (const auto& v : mesh.vertices)
    out.max_radius_m = std::max(out.max_radius_m, ((v - p_OR) - p_ROcm).norm());
  return out;
}

}  // namespace quadgrasp
