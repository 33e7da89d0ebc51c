// Is a point Q inside a closed triangle mesh? The nearest face along a ray from it, of
// either orientation, is a back face (its outward normal along the ray: the ray leaves
// the solid there) exactly when the point is inside. One ray through the BVH; used to
// tell a pad that starts inside the object (wider than the stroke there). A point
// whose ray escapes without a hit is outside.
#pragma once

#include <Eigen/Core>

#include "core/geometry/triangle_bvh.h"

namespace quadgrasp {

bool inside_mesh(const TriangleBvh& bvh, const Eigen::Vector3d& p_OQ, const Eigen::Vector3d& d_O);

}  // namespace quadgrasp
