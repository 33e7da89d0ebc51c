// Hierarchical face clustering with quadric fits (Garland, Willmott, Heckbert 2001,
// with quadrics as in Tsuji et al.; DESIGN §1.2).
//
// Starts with one cluster per face; the dual graph joins faces that share an edge,
// except across a crease sharper than `crease_angle_deg` (a box's edges, a cap's rim:
// no smooth quadric patch spans them, and without the barrier two faces of a box fit
// the degenerate quadric "pair of planes" with zero error). Repeatedly merges the
// adjacent pair whose merged fit has the least error. The error of a cluster with
// fewer than `min_quadric_faces` faces is its plane fit's (few points fit any quadric);
// larger ones take the better of the plane and Taubin quadric fits. A merge costs the
// rms distance of the worse served part to the merged fit (see merge_error_m). The merge order
// does not depend on any threshold, so one run gives the whole merge tree up to
// `max_error_m`; cutting it at a threshold gives a level (segmentation.h).
//
// Cost: O(n log n) priority-queue work plus one 9×9 fit per candidate pair. Memory:
// the moments of the live clusters only (280 bytes each; a 100k-face mesh needs 28 MB,
// on this VM every fresh page costs ~10 µs), plus those kept at each level cut.
#pragma once

#include <array>
#include <cstdint>
#include <functional>
#include <unordered_map>
#include <vector>

#include "core/common/deadline.h"
#include "core/common/mesh.h"
#include "core/common/thread_pool.h"
#include "core/geometry/quadric_moments.h"

namespace quadgrasp {

// The default segmentation levels, rms error thresholds in metres (DESIGN §3's
// `--levels`, the API's `levels`): SegmentationOptions, the command line and the
// requests all take them from here.
inline constexpr std::array<double, 4> kDefaultLevels_m = {0.001, 0.002, 0.004, 0.008};

struct ClusteringOptions {
  double max_error_m = kDefaultLevels_m.back();  // stop merging past the coarsest level
  // Thresholds whose levels will be cut (ascending, each ≤ max_error_m): the tree keeps
  // the moments of the clusters alive at each cut, and only those.
  std::vector<double> level_errors_m;
  int min_quadric_faces = 12;    // smaller clusters are judged by their plane fit
  double crease_angle_deg = 60;  // no merge across a sharper dihedral
};

// A mesh edge and the faces on either side (f1 = -1 on a border edge). Non-manifold
// edges appear once per pair of their faces. Sorted by (v0, v1); the same on a pool.
struct MeshEdge {
  int32_t v0, v1, f0, f1;
};
std::vector<MeshEdge> mesh_edges(const Mesh& mesh, ThreadPool* pool = nullptr);

struct Merge {
  int32_t a, b;    // the merged nodes; the new node's id is face_count + merge index
  double error_m;  // rms error of the merged fit, metres
};

// The clusters alive just before the first merge whose error exceeds a threshold.
struct LevelCut {
  double max_error_m = 0;
  size_t merges = 0;                                    // the prefix of the merge order
  std::unordered_map<int32_t, QuadricMoments> moments;  // by node id of each live cluster
};

struct MergeTree {
  NormalizedFrame frame;
  int32_t face_count = 0;
  std::vector<Merge> merges;        // in merge order
  std::vector<int32_t> node_faces;  // face count of each node: faces first, then one per merge
  std::vector<LevelCut> cuts;       // one per ClusteringOptions::level_errors_m
  std::vector<MeshEdge> edges;      // the mesh's edges, kept for boundaries
  size_t fits = 0;                  // how many merge costs were evaluated
};

// The frame the moments are taken in: bounding-box centre, half its diagonal.
NormalizedFrame normalized_frame(const Mesh& mesh);

// The cost of merging two clusters, metres: the rms distance of the worse served of
// the two parts to the surface fitted to their union (and never less than the union's
// own rms). An area-weighted rms alone lets a large, well-fitted cluster swallow a
// small different one (a bottle's lower body absorbs half of its waist at 0.6 mm
// rms); asking the fit to serve each part keeps the waist its own hyperboloid.
double merge_error_m(const QuadricMoments& a, int32_t faces_a, const QuadricMoments& b,
                     int32_t faces_b, const ClusteringOptions& options, double frame_scale);

// With a pool, the faces' moments and the first fit of every pair of neighbours (about
// 60 % of the fits) are spread over it; the merging itself is sequential. The same tree
// on any number of workers. merging_starts, when given, is called once, on the calling
// thread, as the sequential merging begins: from then on the pool's threads are not
// needed (a caller with other work for its cores can start it there).
MergeTree build_merge_tree(const Mesh& mesh, const ClusteringOptions& options,
                           const Deadline& deadline = {}, ThreadPool* pool = nullptr,
                           const std::function<void()>& merging_starts = {});

}  // namespace quadgrasp
