// Segmentation: the merge tree cut at several error thresholds, one bounded quadric
// per cluster (DESIGN §1.2-1.3).
//
// A level at threshold t is the clustering just before the first merge whose error
// exceeds t. Each cluster carries its fit in object coordinates (metres), its
// canonical form and type, its faces, and for each pair of neighbouring clusters the
// mesh vertices on their shared boundary (the points the common cutting plane of a
// constriction is fitted to). Cluster ids are per level, largest cluster first.
//
// A Segmentation does not depend on the gripper: it is what the server caches per mesh.
#pragma once

#include <cstdint>
#include <vector>

#include "core/common/deadline.h"
#include "core/common/mesh.h"
#include "core/geometry/canonical_form.h"
#include "core/segmentation/face_clustering.h"

namespace quadgrasp {

struct SegmentationOptions {
  std::vector<double> levels_m{kDefaultLevels_m.begin(),
                               kDefaultLevels_m.end()};  // rms error thresholds
  ClusteringOptions clustering;  // max_error_m is raised to the largest level
};

struct Cluster {
  int32_t id = 0;
  CanonicalForm form;
  // f_O over p = [x², y², z², xy, yz, zx, x, y, z, 1] in metres, unit norm, signed so
  // that f > 0 outside the object; a plane's form.R_CO row 2 (z_C) is its outward normal.
  QuadricCoefficients coefficients = QuadricCoefficients::Zero();
  double rms_error_m = 0;
  std::vector<int32_t> faces;     // sorted face indices
  std::vector<int32_t> vertices;  // sorted vertex indices
  double area_m2 = 0;
};

// Two clusters that share mesh edges (across creases too), and the shared vertices.
struct ClusterBoundary {
  int32_t a = 0, b = 0;           // cluster ids, a < b
  std::vector<int32_t> vertices;  // sorted mesh vertex indices on the shared edges
};

struct SegmentationLevel {
  double max_error_m = 0;
  std::vector<Cluster> clusters;
  std::vector<ClusterBoundary> boundaries;  // sorted by (a, b); the adjacency list
};

struct Segmentation {
  std::vector<SegmentationLevel> levels;  // by increasing max_error_m
  size_t merges = 0, fits = 0;
};

// Throws InputError (invalid_argument) for levels that are not positive and finite.
// With a pool, part of the work is spread over it (build_merge_tree()'s first fits, and
// the levels, one job each): the same segmentation on any number of workers.
// merging_starts: see build_merge_tree() (called once, unless segment() throws first).
Segmentation segment(const Mesh& mesh, const SegmentationOptions& options,
                     const Deadline& deadline = {}, ThreadPool* pool = nullptr,
                     const std::function<void()>& merging_starts = {});

// The level at threshold t from an existing merge tree, which must have been built with
// t among ClusteringOptions::level_errors_m.
SegmentationLevel cut_level(const Mesh& mesh, const MergeTree& tree, double max_error_m,
                            const ClusteringOptions& options);

}  // namespace quadgrasp
