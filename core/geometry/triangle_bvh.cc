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
// which bounds the depth by kSahDepth + log2(faces) and so a walk's stack
// (TriangleBvh::kWalkStack).
constexpr int kSahDepth = 48;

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

// The binary tree the builder makes, in depth-first order (a node's first child follows
// it; `first` is the second).
struct BinaryNode {
  double lo[3], hi[3];  // box, object frame O, metres
  int32_t first = 0;    // leaf: first triangle; inner: index of the second child
  int32_t count = 0;    // triangles in a leaf; 0 for an inner node
};

struct Builder {
  std::vector<Box> boxes;                  // per face
  std::vector<Eigen::Vector3d> centroids;  // per face
  std::vector<int32_t> order;              // face indices, permuted into leaf order
  std::vector<BinaryNode>& nodes;

  // Builds the subtree over order[begin, end) at nodes[index]; the children are
  // appended depth-first.
  void build(int32_t index, int32_t begin, int32_t end, int depth) {
    Box box, centroid_box;
    for (int32_t k = begin; k < end; ++k) {
      box.grow(boxes[order[k]]);
      centroid_box.grow(centroids[order[k]]);
    }
    BinaryNode& node = nodes[index];
    for (int i = 0; i < 3; ++i) {
      node.lo[i] = box.lo[i];
      node.hi[i] = box.hi[i];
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

// How many nodes collapse() makes for binary inner node n: one, and those of its
// children's or grandchildren's inner nodes below it.
int32_t count_nodes(const std::vector<BinaryNode>& nodes, int32_t n) {
  int32_t count = 1;
  for (int32_t child : {n + 1, nodes[n].first}) {
    if (nodes[child].count > 0) continue;
    for (int32_t grandchild : {child + 1, nodes[child].first})
      if (nodes[grandchild].count == 0) count += count_nodes(nodes, grandchild);
  }
  return count;
}

// The four-wide node of binary inner node n, appended to `out` with those below it
// (depth first); its index there.
int32_t collapse(const std::vector<BinaryNode>& binary, int32_t n,
                 std::vector<TriangleBvh::Node>& out) {
  const int32_t index = int32_t(out.size());
  out.emplace_back();
  int32_t children[4], count = 0;  // binary nodes, in depth-first order
  for (int32_t child : {n + 1, binary[n].first}) {
    if (binary[child].count > 0) {
      children[count++] = child;
    } else {
      children[count++] = child + 1;
      children[count++] = binary[child].first;
    }
  }
  TriangleBvh::Node& node = out[index];
  for (int k = 0; k < 4; ++k) {
    if (k >= count) {  // no child: an empty box, never met
      for (int i = 0; i < 3; ++i) node.lo[i][k] = 1, node.hi[i][k] = 0;
      node.ref[k] = 0, node.count[k] = -1;
      continue;
    }
    const BinaryNode& c = binary[children[k]];
    for (int i = 0; i < 3; ++i) node.lo[i][k] = c.lo[i], node.hi[i][k] = c.hi[i];
    node.ref[k] = c.first, node.count[k] = c.count;
  }
  for (int k = 0; k < count; ++k)
    if (binary[children[k]].count == 0) {
      const int32_t below = collapse(binary, children[k], out);  // may move `out`: index again
      out[index].ref[k] = below;
    }
  return index;
}

}  // namespace

TriangleBvh build_triangle_bvh(const Mesh& mesh) {
  TriangleBvh bvh;
  const size_t n = mesh.faces.size();
  if (n == 0) return bvh;
  std::vector<BinaryNode> binary;
  Builder builder{std::vector<Box>(n), std::vector<Eigen::Vector3d>(n), std::vector<int32_t>(n),
                  binary};
  for (size_t f = 0; f < n; ++f) {
    Box box;
    for (int32_t v : mesh.faces[f]) box.grow(mesh.vertices[v]);
    builder.boxes[f] = box;
    builder.centroids[f] = (box.lo + box.hi) / 2;  // of the box: cheaper, as good for binning
    builder.order[f] = static_cast<int32_t>(f);
  }
  // ~n/3.5 leaves at kLeafSize 4 and as many inner nodes, 0.57n in all (0.55n for the
  // shipped bottle): room for 2n/3.
  binary.reserve(2 * n / 3 + 16);
  binary.emplace_back();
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
  bvh.vertices.shrink_to_fit();
  if (binary[0].count == 0) {
    bvh.nodes.reserve(size_t(count_nodes(binary, 0)));  // exactly: no copy to shrink
    collapse(binary, 0, bvh.nodes);
  } else {  // the root is a leaf: one node with it as its only child
    TriangleBvh::Node& node = bvh.nodes.emplace_back();
    for (int k = 0; k < 4; ++k) {
      for (int i = 0; i < 3; ++i)
        node.lo[i][k] = k ? 1 : binary[0].lo[i], node.hi[i][k] = k ? 0 : binary[0].hi[i];
      node.ref[k] = 0, node.count[k] = k ? -1 : binary[0].count;
    }
  }
  return bvh;
}

RayHit first_front_hit(const TriangleBvh& bvh, const Eigen::Vector3d& p_OS,
                       const Eigen::Vector3d& d_O, double t_max) {
  RayHit hit;
  if (bvh.nodes.empty()) return hit;
  double best = t_max;
  const SlabRay ray(p_OS, d_O);
  // A stack of nodes (count 0) and leaves (their first triangle and count > 0), each with
  // where the ray enters its box; nearer children are pushed last.
  struct Entry {
    int32_t ref, count;
    double t_enter;
  };
  Entry stack[TriangleBvh::kWalkStack];
  int top = 0;
  stack[top++] = {0, 0, 0.0};
  while (top > 0) {
    const Entry entry = stack[--top];
    if (entry.t_enter > best) continue;  // a nearer hit was found since it was pushed
    if (entry.count > 0) {
      for (int32_t k = entry.ref; k < entry.ref + entry.count; ++k) {
        const TriangleBvh::Triangle tri = bvh.triangle(k);
        const double t = front_face_entry(tri, p_OS, d_O);
        if (t >= 0 && t < best) {
          best = t;
          hit = {t, tri.face};
        }
      }
      continue;
    }
    const TriangleBvh::Node& node = bvh.nodes[entry.ref];
    double enter[4], leave[4];
    ray.hits(node, best, enter, leave);
    // The children met, nearest first (ties in the tree's order), pushed farthest first.
    int order[4], met = 0;
    for (int k = 0; k < 4; ++k) {
      if (node.count[k] < 0 || !(enter[k] <= leave[k])) continue;
      int j = met++;
      for (; j > 0 && enter[order[j - 1]] > enter[k]; --j) order[j] = order[j - 1];
      order[j] = k;
    }
    for (int j = met - 1; j >= 0; --j) {
      const int k = order[j];
      stack[top++] = {node.ref[k], node.count[k], enter[k]};
    }
  }
  return hit;
}

}  // namespace quadgrasp
