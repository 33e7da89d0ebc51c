// The scene a grasp must be executable in (DESIGN §1.6, §3): the object's pose in the
// world, X_WO, and obstacles given in the world frame W (= the object frame O when no
// object pose is given).
//   plane: the half-space behind the normal is solid (a table)
//   box:   a solid box of `size` (metres) centred at X_WB
//   mesh:  a solid triangle mesh with vertices in W
#pragma once

#include <Eigen/Geometry>
#include <memory>
#include <optional>
#include <variant>
#include <vector>

#include "core/common/mesh.h"

namespace quadgrasp {

struct ObstaclePlane {
  Eigen::Vector3d point_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();  // unit, out of the solid side
};
struct ObstacleBox {
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  Eigen::Vector3d size = Eigen::Vector3d::Zero();  // full edge lengths, metres
};
struct ObstacleMesh {
  std::shared_ptr<const Mesh> mesh_W;  // vertices in W
};
using Obstacle = std::variant<ObstaclePlane, ObstacleBox, ObstacleMesh>;

struct Scene {
  std::optional<Eigen::Isometry3d> X_WO;  // absent: W = O
  std::vector<Obstacle> obstacles;
  Eigen::Isometry3d object_pose() const { return X_WO.value_or(Eigen::Isometry3d::Identity()); }
};

}  // namespace quadgrasp
