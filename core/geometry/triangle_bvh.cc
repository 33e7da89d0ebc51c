#include "core/geometry/triangle_bvh.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <array>
#include <cmath>

namespace quadgrasp {
namespace {

constexpr int kBins = 12;
constexpr int kLeafSize = 4;
// SAH may split unevenly; past this depth the builder splits at the median instead,
// which bounds the depth by kSahDepth + log2(faces) and so the query stack.
constexpr int kSahDepth = 48;
constexpr int kMaxDepth = kSahDepth + 40;

struct Box {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(std::numeric_limits<double>::infinity());
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-std::numeric_limits<double>::infinity());
  void grow(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void grow(const Box& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  double half_area() const {
    if (!(hi.x() >= lo.x())) return 0;
    const Eigen::Vector3d e = hi - lo;
    return e.x() * e.y() + e.y() * e.z() + e.z() * e.x();
  }
};

struct Builder {
  std::vector<Box> boxes;                  // per face
  std::vector<Eigen::Vector3d> centroids;  // per face
  std::vector<int32_t> order;              // face indices, permuted into leaf order
  std::vector<TriangleBvh::Node>& nodes;

  // Builds the subtree over order[begin, end) at nodes[index]; the children are
  // appended depth-first.
  void build(int32_t index, int32_t begin, int32_t end, int depth) {
    Box box, centroid_box;
    for (int32_t k = begin; k < end; ++k) {
      box.grow(boxes[order[k]]);
      centroid_box.grow(centroids[order[k]]);
    }
    TriangleBvh::Node& node = nodes[index];
    for (int i = 0; i < 3; ++i) {
      node.box[0][i] = box.lo[i];
      node.box[1][i] = box.hi[i];
    }
    const int32_t count = end - begin;
    int axis = 0;
    const Eigen::Vector3d extent = centroid_box.hi - centroid_box.lo;
    extent.maxCoeff(&axis);
    if (count <= kLeafSize || !(extent[axis] > 0)) {
      node.first = begin;
      node.count = count;
      return;
    }

    // Binned SAH along the longest centroid axis.
    std::array<Box, kBins> bin_box;
    std::array<int32_t, kBins> bin_count{};
    const double lo = centroid_box.lo[axis], scale = kBins / extent[axis];
    const auto bin_of = [&](int32_t face) {
      return std::min(kBins - 1, static_cast<int>((centroids[face][axis] - lo) * scale));
    };
    for (int32_t k = begin; k < end; ++k) {
      const int b = bin_of(order[k]);
      ++bin_count[b];
      bin_box[b].grow(boxes[order[k]]);
    }
    std::array<double, kBins> right_cost{};
    Box acc;
    int32_t n = 0;
    for (int b = kBins - 1; b > 0; --b) {
      acc.grow(bin_box[b]);
      n += bin_count[b];
      right_cost[b] = acc.half_area() * n;
    }
    double best = std::numeric_limits<double>::infinity();
    int best_split = -1;
    acc = Box();
    n = 0;
    for (int b = 0; b + 1 < kBins; ++b) {
      acc.grow(bin_box[b]);
      n += bin_count[b];
      const double cost = acc.half_area() * n + right_cost[b + 1];
      if (n > 0 && n < count && cost < best) {
        best = cost;
        best_split = b;
      }
    }
    int32_t mid;
    if (best_split < 0 || depth >= kSahDepth) {
      // All centroids in one bin, or too deep: a median split still halves.
      mid = begin + count / 2;
      std::nth_element(
          order.begin() + begin, order.begin() + mid, order.begin() + end,
          [&](int32_t a, int32_t b) { return centroids[a][axis] < centroids[b][axis]; });
    } else {
      mid =
          static_cast<int32_t>(std::partition(order.begin() + begin, order.begin() + end,
                                              [&](int32_t f) { return bin_of(f) <= best_split; }) -
                               order.begin());
    }
    const int32_t left = static_cast<int32_t>(nodes.size());
    nodes.emplace_back();
    build(left, begin, mid, depth + 1);
    const int32_t right = static_cast<int32_t>(nodes.size());
    nodes.emplace_back();
    nodes[index].first = right;  // `node` may dangle after the appends
    nodes[index].count = 0;
    build(right, mid, end, depth + 1);
  }
};

// A ray as the slab test takes it: its start, 1/d (zero components replaced by huge
// finite values, so that 0 · 1/d cannot make a NaN), and which of a box's faces it
// meets first along each axis: lo where 1/d ≥ 0, hi where it is negative. Rounding keeps
// (lo − p)·(1/d) ≤ (hi − p)·(1/d) for a positive 1/d and ≥ for a negative one, so the
// entry and exit are those of the test that computes both and swaps them, to the bit,
// without its branch per axis.
struct SlabRay {
  double p[3], inv_d[3];
  int near[3];  // the corner of a node's box (Node::box) the ray meets first along the axis
  explicit SlabRay(const Eigen::Vector3d& p_OS, const Eigen::Vector3d& inv) {
    for (int i = 0; i < 3; ++i) p[i] = p_OS[i], inv_d[i] = inv[i], near[i] = inv[i] < 0;
  }
  // Whether the ray meets the node's box before t_max, and where it enters it.
  [[gnu::always_inline]] bool hits(const TriangleBvh::Node& node, double t_max,
                                   double* t_enter) const {
    double t0 = 0, t1 = t_max;
    for (int i = 0; i < 3; ++i) {
      const double a = (node.box[near[i]][i] - p[i]) * inv_d[i];
      const double b = (node.box[1 - near[i]][i] - p[i]) * inv_d[i];
      t0 = a > t0 ? a : t0;
      t1 = b < t1 ? b : t1;
    }
    *t_enter = t0;
    return t0 <= t1;
  }
};

}  // namespace

TriangleBvh build_triangle_bvh(const Mesh& mesh) {
  TriangleBvh bvh;
  const size_t n = mesh.faces.size();
  if (n == 0) return bvh;
  Builder builder{std::vector<Box>(n), std::vector<Eigen::Vector3d>(n), std::vector<int32_t>(n),
                  bvh.nodes};
  for (size_t f = 0; f < n; ++f) {
    Box box;
    for (int32_t v : mesh.faces[f]) box.grow(mesh.vertices[v]);
    builder.boxes[f] = box;
    builder.centroids[f] = (box.lo + box.hi) / 2;  // of the box: cheaper, as good for binning
    builder.order[f] = static_cast<int32_t>(f);
  }
  // ~n/3.5 leaves at kLeafSize 4 and as many inner nodes, 0.57n in all (0.55n for the
  // shipped bottle): room for 2n/3, then no more than the tree holds.
  bvh.nodes.reserve(2 * n / 3 + 16);
  bvh.nodes.emplace_back();
  builder.build(0, 0, static_cast<int32_t>(n), 0);
  // The corners renumbered in order of first use along the leaves: a leaf's vertices
  // sit together in memory as its faces do.
  bvh.faces.resize(n);
  std::vector<int32_t> renumbered(mesh.vertices.size(), -1);
  bvh.vertices.reserve(mesh.vertices.size());  // all of them, unless some is in no face
  for (size_t k = 0; k < n; ++k) {
    const int32_t f = builder.order[k];
    TriangleBvh::Corners& c = bvh.faces[k];
    c.face = f;
    for (int i = 0; i < 3; ++i) {
      int32_t& v = renumbered[mesh.faces[f][i]];
      if (v < 0)
        v = int32_t(bvh.vertices.size()), bvh.vertices.push_back(mesh.vertices[mesh.faces[f][i]]);
      c.v[i] = v;
    }
  }
  bvh.nodes.shrink_to_fit();
  bvh.vertices.shrink_to_fit();
  return bvh;
}

RayHit first_front_hit(const TriangleBvh& bvh, const Eigen::Vector3d& p_OS,
                       const Eigen::Vector3d& d_O, double t_max) {
  RayHit hit;
  if (bvh.nodes.empty()) return hit;
  Eigen::Vector3d inv_d;
  for (int i = 0; i < 3; ++i)
    inv_d[i] = std::abs(d_O[i]) > 1e-300 ? 1 / d_O[i] : std::copysign(1e300, d_O[i]);
  double best = t_max;
  const SlabRay ray(p_OS, inv_d);
  struct Entry {
    int32_t node;
    double t_enter;
  };
  Entry stack[kMaxDepth + 2];
  int top = 0;
  double t_root;
  if (!ray.hits(bvh.nodes[0], best, &t_root)) return hit;
  stack[top++] = {0, t_root};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.t_enter > best) continue;  // a nearer hit was found since it was pushed
    const TriangleBvh::Node& node = bvh.nodes[entry.node];
    if (node.count > 0) {
      for (int32_t k = node.first; k < node.first + node.count; ++k) {
        const TriangleBvh::Triangle tri = bvh.triangle(k);
        const double t = front_face_entry(tri, p_OS, d_O);
        if (t >= 0 && t < best) {
          best = t;
          hit = {t, tri.face};
        }
      }
      continue;
    }
    // Inner node: push the farther child first so the nearer one is visited first.
    const int32_t a = entry.node + 1, b = node.first;
    double ta, tb;
    const bool ha = ray.hits(bvh.nodes[a], best, &ta);
    const bool hb = ray.hits(bvh.nodes[b], best, &tb);
    if (ha && hb) {
      if (ta <= tb) {
        stack[top++] = {b, tb};
        stack[top++] = {a, ta};
      } else {
        stack[top++] = {a, ta};
        stack[top++] = {b, tb};
      }
    } else if (ha) {
      stack[top++] = {a, ta};
    } else if (hb) {
      stack[top++] = {b, tb};
    }
  }
  return hit;
}

}  // namespace quadgrasp
