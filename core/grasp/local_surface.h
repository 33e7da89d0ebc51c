// Quadrics fitted to the mesh right under a pad: the `quadric` contact model's surface.
//
// A cluster's quadric is a compromise over the whole cluster: the 1 mm waist cluster
// of a PET bottle spans ±20 mm and its hyperboloid misses the waist's bottom by
// 0.5 mm, enough to turn the true two-patch contact (CC2) into one patch and cost 10 %
// of e_n. So the pad first touches the cluster's quadric, and then the target's faces
// within reach of the pad (its footprint, from 3 mm before the first touch to 3 mm past
// the closing depth) are fitted again, one quadric per target cluster, with the
// moments precomputed per face: the pad's rays are cast on those. Few faces (< 12)
// give a plane fit. Where no quadric fits the faces under a pad (a cap's rim and the
// flare below it, rms error over a tenth of the closing depth) the caller presses that
// pad on the mesh instead. Pure functions; FaceMoments is immutable and shareable.
#pragma once

#include <Eigen/Geometry>
#include <optional>
#include <vector>

#include "core/common/mesh.h"
#include "core/geometry/quadric_fit.h"
#include "core/geometry/quadric_moments.h"
#include "core/geometry/triangle_bvh.h"

namespace quadgrasp {

// What the refit needs per face, computed once per mesh.
struct FaceMoments {
  NormalizedFrame frame;
  std::vector<QuadricMoments> faces;       // per mesh face, in `frame`
  std::vector<Eigen::Vector3d> centroids;  // per face, in O, metres
  std::vector<Eigen::Vector3d> normals;    // unit, outward (counter-clockwise), in O
  double half_face_size_m = 0;             // half the median longest edge
};
FaceMoments face_moments(const Mesh& mesh);

// Faces whose centroid lies in the axis-aligned box [lo, hi] (O, metres), in the BVH's
// leaf order; the box is grown by 1e-9 m, so every face whose exact centroid
// (FaceMoments::centroids) is inside is among them, for the caller's exact test.
void faces_with_centroid_in_box(const TriangleBvh& bvh, const Eigen::Vector3d& lo,
                                const Eigen::Vector3d& hi, std::vector<int32_t>& out);

// Taubin fit of the faces (a plane fit for fewer than 12), in O, signed so that f > 0
// outside (the faces' counter-clockwise normals), and its rms error. nullopt for no face.
struct LocalFit {
  QuadricCoefficients f_O;
  double rms_error_m = 0;
};
std::optional<LocalFit> fit_faces(const FaceMoments& moments, const std::vector<int32_t>& faces);

}  // namespace quadgrasp
