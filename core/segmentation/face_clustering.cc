#include "core/segmentation/face_clustering.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <numbers>
#include <queue>
#include <span>

#include "core/common/scratch_array.h"
#include "core/geometry/quadric_fit.h"

namespace quadgrasp {

std::vector<MeshEdge> mesh_edges(const Mesh& mesh, ThreadPool* pool) {
  struct HalfEdge {
    uint64_t key;
    int32_t face;
  };
  // On huge pages (ScratchArray): 16 B a face corner, ~0.9 MB for 19k faces, which the
  // server's malloc would map afresh in 4 KiB pages for every segmentation.
  ScratchArray<HalfEdge> scratch(mesh.faces.size() * 3);  // every one written below
  const std::span<HalfEdge> half(scratch.data(), scratch.size());
  for (size_t f = 0; f < mesh.faces.size(); ++f)
    for (int k = 0; k < 3; ++k) {
      uint32_t v = mesh.faces[f][k], w = mesh.faces[f][(k + 1) % 3];
      if (v > w) std::swap(v, w);
      half[3 * f + k] = {(uint64_t(v) << 32) | w, int32_t(f)};
    }
  // A total order (no two half-edges are equal), so the two sorted halves merge into
  // exactly what one sort gives.
  const auto before = [](const HalfEdge& x, const HalfEdge& y) {
    return x.key != y.key ? x.key < y.key : x.face < y.face;
  };
  const auto middle = half.begin() + std::ptrdiff_t(half.size() / 2);
  parallel_for(pool, 2, [&](size_t i) {
    if (i == 0)
      std::sort(half.begin(), middle, before);
    else
      std::sort(middle, half.end(), before);
  });
  // Merged out of place into a second array on huge pages (std::inplace_merge would take
  // a buffer of its own from malloc).
  ScratchArray<HalfEdge> merged_scratch(half.size());
  const std::span<HalfEdge> sorted(merged_scratch.data(), merged_scratch.size());
  std::merge(half.begin(), middle, middle, half.end(), sorted.begin(), before);
  std::vector<MeshEdge> edges;
  edges.reserve(sorted.size() / 2 + 16);
  for (size_t i = 0; i < sorted.size();) {
    size_t j = i;
    while (j < sorted.size() && sorted[j].key == sorted[i].key) ++j;
    const int32_t v0 = int32_t(sorted[i].key >> 32), v1 = int32_t(sorted[i].key & 0xffffffffu);
    if (j - i == 1) edges.push_back({v0, v1, sorted[i].face, -1});
    for (size_t a = i; a < j; ++a)
      for (size_t b = a + 1; b < j; ++b) edges.push_back({v0, v1, sorted[a].face, sorted[b].face});
    i = j;
  }
  return edges;
}

NormalizedFrame normalized_frame(const Mesh& mesh) {
  NormalizedFrame frame;
  if (mesh.vertices.empty()) return frame;
  Eigen::Vector3d lo = mesh.vertices[0], hi = lo;
  for (const auto& v : mesh.vertices) lo = lo.cwiseMin(v), hi = hi.cwiseMax(v);
  frame.center = (lo + hi) / 2;
  frame.scale = std::max((hi - lo).norm() / 2, 1e-12);
  return frame;
}

double merge_error_m(const QuadricMoments& a, int32_t faces_a, const QuadricMoments& b,
                     int32_t faces_b, const ClusteringOptions& options, double frame_scale) {
  QuadricMoments m = a;
  m += b;
  const PlaneFit plane = fit_plane(m);
  double worst_sq =
      std::max({plane.mean_sq_distance, residual_sq(plane, a), residual_sq(plane, b)});
  // A flat union needs no quadric (below ~0.1 µm it cannot do better), nor a small one.
  if (faces_a + faces_b >= options.min_quadric_faces && std::sqrt(worst_sq) * frame_scale > 1e-7) {
    const QuadricFit quadric = fit_quadric(m);
    if (quadric.mean_sq_distance < plane.mean_sq_distance)
      worst_sq = std::min(worst_sq, std::max({quadric.mean_sq_distance, residual_sq(quadric, a),
                                              residual_sq(quadric, b)}));
  }
  return std::sqrt(worst_sq) * frame_scale;
}

namespace {

// A pair of adjacent live clusters in the queue, named by slot, with the versions
// the slots had when the entry was pushed. error_m is exact only while both
// versions are unchanged; an estimate is pushed one version behind (kEstimate), so
// it is fitted when it reaches the top like a stale entry. 24 bytes: the queue's
// sift-down, a cache miss per level, is most of the merging loop's own time.
struct Candidate {
  double error_m;
  int32_t a, b;
  uint32_t version_a, version_b;
  bool operator>(const Candidate& o) const { return error_m > o.error_m; }
};
constexpr uint32_t kEstimate = 1;  // subtracted from version_a

// A neighbour and the best known estimate of the error of merging with it.
struct Neighbour {
  int32_t slot;
  double error_m;
};
using Neighbours = std::vector<Neighbour>;  // sorted by slot

inline Neighbours::iterator lower(Neighbours& list, int32_t slot) {
  return std::lower_bound(list.begin(), list.end(), slot,
                          [](const Neighbour& x, int32_t v) { return x.slot < v; });
}
inline Neighbour* find(Neighbours& list, int32_t slot) {
  auto it = lower(list, slot);
  return it != list.end() && it->slot == slot ? &*it : nullptr;
}

// The entry of `from` becomes `to` in a sorted list holding `from` and not `to`: one
// move of the entries between the two places (an erase and an insert move the tail
// twice).
void rename(Neighbours& list, int32_t from, Neighbour to) {
  const auto old_place = lower(list, from), new_place = lower(list, to.slot);
  if (old_place < new_place) {
    std::move(old_place + 1, new_place, old_place);
    *(new_place - 1) = to;
  } else {
    std::move_backward(new_place, old_place, old_place + 1);
    *new_place = to;
  }
}

// step(i) for every i in [0, n) on the pool (or here without one), in blocks of 1024:
// the per-face steps are a microsecond each, too short to be a pool job one by one.
void in_blocks(ThreadPool* pool, size_t n, const std::function<void(size_t)>& step) {
  constexpr size_t kBlock = 1024;
  parallel_for(pool, (n + kBlock - 1) / kBlock, [&](size_t block) {
    for (size_t i = block * kBlock, end = std::min(n, i + kBlock); i < end; ++i) step(i);
  });
}

using MergeQueue = std::priority_queue<Candidate, std::vector<Candidate>, std::greater<>>;

// The state of build_merge_tree()'s greedy merging, over cluster slots (below), with
// its steps. Moments live in slots (a live cluster's), summed in place on a merge.
struct GreedyMerging {
  const ClusteringOptions& options;
  MergeTree& tree;
  int32_t n;                             // faces: the first n slots and tree nodes
  double scale;                          // of the tree's normalized frame
  ScratchArray<QuadricMoments> moments;  // each slot written by start_from_faces()
  std::vector<int32_t> node_of;          // slot -> tree node
  std::vector<uint32_t> version;
  std::vector<char> alive;
  std::vector<Neighbours> nbrs;
  Neighbours merged_nbrs;  // merge()'s scratch: the survivor's next list
  size_t next_cut = 0;

  GreedyMerging(const ClusteringOptions& o, MergeTree& t)
      : options(o),
        tree(t),
        n(t.face_count),
        scale(t.frame.scale),
        moments(size_t(n)),
        node_of(n),
        version(n, 0),
        alive(n, 1),
        nbrs(n) {
    for (int32_t f = 0; f < n; ++f) node_of[f] = f;
  }

  // One slot per face: its moments, a one-face tree node; returns the faces' normals.
  std::vector<Eigen::Vector3d> start_from_faces(const Mesh& mesh, ThreadPool* pool) {
    tree.node_faces.reserve(size_t(2) * n);
    tree.node_faces.assign(size_t(n), 1);
    std::vector<Eigen::Vector3d> normals(n);
    in_blocks(pool, size_t(n), [&](size_t f) {
      const auto& F = mesh.faces[f];
      const Eigen::Vector3d a = tree.frame.to_normalized(mesh.vertices[F[0]]),
                            b = tree.frame.to_normalized(mesh.vertices[F[1]]),
                            c = tree.frame.to_normalized(mesh.vertices[F[2]]);
      moments[f] = triangle_moments(a, b, c);
      normals[f] = (b - a).cross(c - a).normalized();
    });
    return normals;
  }

  double merged_error(int32_t x, int32_t y) {
    ++tree.fits;
    return merge_error_m(moments[x], tree.node_faces[node_of[x]], moments[y],
                         tree.node_faces[node_of[y]], options, scale);
  }

  // Faces joined by an edge that is no crease are neighbours; every such pair, fitted,
  // is a first queue entry (the fits, most of the fits of a whole run, on the pool).
  std::vector<Candidate> join_neighbours(const std::vector<Eigen::Vector3d>& normals,
                                         ThreadPool* pool) {
    const double cos_crease = std::cos(options.crease_angle_deg * std::numbers::pi / 180.0);
    for (const auto& e : tree.edges) {
      if (e.f1 < 0 || e.f0 == e.f1) continue;
      if (normals[e.f0].dot(normals[e.f1]) < cos_crease) continue;
      nbrs[e.f0].push_back({e.f1, 0});
      nbrs[e.f1].push_back({e.f0, 0});
    }
    std::vector<Candidate> initial;
    initial.reserve(tree.edges.size());
    for (int32_t f = 0; f < n; ++f) {
      auto& v = nbrs[f];
      std::sort(v.begin(), v.end(),
                [](const Neighbour& x, const Neighbour& y) { return x.slot < y.slot; });
      v.erase(std::unique(v.begin(), v.end(),
                          [](const Neighbour& x, const Neighbour& y) { return x.slot == y.slot; }),
              v.end());
      for (auto& g : v)
        if (g.slot > f) initial.push_back({0, f, g.slot, 0, 0});
    }
    in_blocks(pool, initial.size(), [&](size_t i) {
      Candidate& c = initial[i];
      c.error_m = merge_error_m(moments[c.a], 1, moments[c.b], 1, options, scale);
    });
    tree.fits += initial.size();
    for (const auto& c : initial)
      find(nbrs[c.a], c.b)->error_m = find(nbrs[c.b], c.a)->error_m = c.error_m;
    return initial;
  }

  // Whether the queue's top entry (popped, both slots alive, within max_error_m) is to
  // be merged now: an estimate or a stale entry is fitted first, and goes back with
  // its true key when that is no longer the smallest (or is dropped past max_error_m).
  bool exact_and_smallest(Candidate& top, MergeQueue& queue) {
    if (top.version_a == version[top.a] && top.version_b == version[top.b]) return true;
    top = {merged_error(top.a, top.b), top.a, top.b, version[top.a], version[top.b]};
    find(nbrs[top.a], top.b)->error_m = find(nbrs[top.b], top.a)->error_m = top.error_m;
    if (!queue.empty() && top.error_m > queue.top().error_m) {
      queue.push(top);
      return false;
    }
    return !(top.error_m > options.max_error_m);
  }

  // Keep the live clusters' moments for every level whose threshold `error_m` passes.
  void cut_levels_below(double error_m) {
    for (; next_cut < options.level_errors_m.size() && error_m > options.level_errors_m[next_cut];
         ++next_cut) {
      LevelCut cut{options.level_errors_m[next_cut], tree.merges.size(), {}};
      for (int32_t slot = 0; slot < n; ++slot)
        if (alive[slot]) cut.moments.emplace(node_of[slot], moments[slot]);
      tree.cuts.push_back(std::move(cut));
    }
  }

  // Merges the pair: the slot with more neighbours survives; the other one's
  // neighbours move over, a new pair queued with its estimate. The survivor's list is
  // rebuilt in one pass over both sorted lists (inserting into it one by one moves its
  // tail each time).
  void merge(const Candidate& top, MergeQueue& queue) {
    int32_t keep = top.a, gone = top.b;
    if (nbrs[gone].size() > nbrs[keep].size()) std::swap(keep, gone);
    const int32_t node = n + int32_t(tree.merges.size());
    tree.merges.push_back({node_of[top.a], node_of[top.b], top.error_m});
    moments[keep] += moments[gone];
    tree.node_faces.push_back(tree.node_faces[node_of[keep]] + tree.node_faces[node_of[gone]]);
    node_of[keep] = node;
    ++version[keep];
    alive[gone] = 0;

    const Neighbours& kept = nbrs[keep];
    Neighbours& next = merged_nbrs;
    next.clear();
    next.reserve(kept.size() + nbrs[gone].size());
    auto k = kept.begin();
    auto copy_kept_below = [&](int32_t slot) {
      for (; k != kept.end() && k->slot < slot; ++k)
        if (k->slot != gone) next.push_back(*k);
    };
    for (const Neighbour& x : nbrs[gone]) {
      if (x.slot == keep) continue;
      copy_kept_below(x.slot);
      Neighbours& theirs = nbrs[x.slot];
      if (k != kept.end() && k->slot == x.slot) {
        // Already a neighbour: its queue entry is now stale and will be refitted.
        const double error_m = std::max(k->error_m, x.error_m);
        next.push_back({x.slot, error_m});
        ++k;
        theirs.erase(lower(theirs, gone));
        find(theirs, keep)->error_m = error_m;
        continue;
      }
      const double estimate = std::max(x.error_m, top.error_m);
      next.push_back({x.slot, estimate});
      rename(theirs, gone, {keep, estimate});
      queue.push({estimate, keep, x.slot, version[keep] - kEstimate, version[x.slot]});
    }
    copy_kept_below(std::numeric_limits<int32_t>::max());
    nbrs[keep].swap(next);
    Neighbours().swap(nbrs[gone]);
  }
};

}  // namespace

// Lazy greedy merging over cluster slots.
//
// A live cluster lives in a slot (initially its face's index); when two merge, the
// one with more neighbours keeps its slot and its queue entries, and only the other's
// neighbours are moved over (small into large: O(n log n) list work overall, where
// re-queueing every neighbour of a growing cluster on every merge costs O(n^1.5) on
// fine meshes). A slot's version counts its merges, so an entry from before a merge is
// known to be an estimate. Estimates are fitted only when they reach the top of the
// queue (most never do: the pair is merged away first); a pair whose true error is no
// longer the smallest goes back with the true key. A new pair's estimate is the larger
// of the merged cluster's own error and the known errors of its parts with that
// neighbour (a merged patch rarely fits better than its parts). The order stays
// independent of any threshold, so the levels are prefixes of one merge sequence.
MergeTree build_merge_tree(const Mesh& mesh, const ClusteringOptions& options,
                           const Deadline& deadline, ThreadPool* pool,
                           const std::function<void()>& merging_starts) {
  MergeTree tree;
  tree.face_count = int32_t(mesh.faces.size());
  tree.frame = normalized_frame(mesh);
  tree.edges = mesh_edges(mesh, pool);
  GreedyMerging merging(options, tree);
  const std::vector<Eigen::Vector3d> normals = merging.start_from_faces(mesh, pool);
  deadline.check();
  MergeQueue queue(std::greater<>{}, merging.join_neighbours(normals, pool));
  if (merging_starts) merging_starts();
  while (!queue.empty()) {
    Candidate top = queue.top();
    queue.pop();
    if (!merging.alive[top.a] || !merging.alive[top.b])
      continue;  // one side was merged into another slot
    if (top.error_m > options.max_error_m) break;
    if (!merging.exact_and_smallest(top, queue)) continue;
    if ((tree.merges.size() & 1023) == 0) deadline.check();
    merging.cut_levels_below(top.error_m);
    merging.merge(top, queue);
  }
  merging.cut_levels_below(std::numeric_limits<double>::infinity());
  return tree;
}

}  // namespace quadgrasp
