// The two rigid placements the pose-parameterised tests run under: the identity and a
// generic motion (a 2.1 rad turn about a skew axis and a 0.93 m shift, metres), as
// (name for the test's instance, pose) pairs. What the pose places depends on the test
// (segmentation_test: O in the mesh's frame N, X_NO; candidates_test: the shape's
// frame L in O, X_OL).
#pragma once

#include <Eigen/Geometry>
#include <string>
#include <utility>
#include <vector>

namespace quadgrasp::testing {

inline std::vector<std::pair<std::string, Eigen::Isometry3d>> identity_and_moved() {
  Eigen::Isometry3d moved = Eigen::Isometry3d::Identity();
  moved.linear() =
      Eigen::AngleAxisd(2.1, Eigen::Vector3d(0.4, -0.7, 0.6).normalized()).toRotationMatrix();
  moved.translation() = Eigen::Vector3d(0.31, -0.12, 0.77);
  return {{"identity", Eigen::Isometry3d::Identity()}, {"moved", moved}};
}

}  // namespace quadgrasp::testing
