#include "core/planning/collision_filter.h"

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/halfspace.h>
#include <fcl/narrowphase/collision.h>

#include <algorithm>

#include "core/geometry/mesh_inside.h"
#include "core/planning/obb_fitter.h"
#include "core/segmentation/face_clustering.h"

namespace quadgrasp {

// The BV type by measured build + query cost (tests/bench/planner_bench.cc, 19k-face
// bottle, the same collisions with any type): OBB builds the planning structures in
// ~100 ms and checks a candidate in 13.6 µs; OBBRSS 146 ms and 14.3 µs; RSS 109 ms and
// 320 µs; AABB 53 ms and 1 ms. In float: half the bytes (182 against 316 B a face, most
// of a cached mesh) and 7.1 µs a candidate, with every plan of tests/bench/compare_plans.py
// the same byte for byte. The model is of the mesh moved to its box's centre, so that a
// float resolves ~1e-7 of the object's size wherever it stands (a model in O would have
// 61 µm between neighbouring floats 600 m out). Its boxes are fitted by obb_fitter.h:
// FCL's fit with a closed-form eigensolver, BM_PlanningContext 29.1 -> 20.3 ms.
using ObjectBvh = fcl::BVHModel<fcl::OBBf>;

class ObjectCollisionModel {
 public:
  std::shared_ptr<ObjectBvh> bvh;  // of the mesh moved by −center (C = O − center)
  Eigen::Vector3d center = Eigen::Vector3d::Zero();
  // A pose in O as the model's frame C sees it, in FCL's float.
  fcl::Transform3f in_model(const Eigen::Isometry3d& X_OB) const {
    Eigen::Isometry3d X_CB = X_OB;
    X_CB.translation() -= center;
    return X_CB.cast<float>();
  }
};

class SceneCollisionModel {
 public:
  struct Entry {
    std::shared_ptr<fcl::CollisionGeometryd> geometry;
    fcl::Transform3d X_WE = fcl::Transform3d::Identity();
  };
  std::vector<Entry> obstacles;
};

size_t object_collision_model_bytes(const ObjectCollisionModel& model) {
  if (!model.bvh) return sizeof(ObjectCollisionModel);
  const ObjectBvh& m = *model.bvh;
  // As endModel() allocates them: 2F − 1 nodes and as many primitive indices, the
  // vertices and triangles at their final counts (it shrinks them to those).
  const size_t faces = size_t(std::max(m.num_tris, 0)),
               vertices = size_t(std::max(m.num_vertices, 0));
  const size_t nodes = faces > 0 ? 2 * faces - 1 : 0;
  return sizeof(ObjectCollisionModel) + sizeof(ObjectBvh) + vertices * sizeof(fcl::Vector3f) +
         faces * sizeof(fcl::Triangle) +
         nodes * (sizeof(fcl::BVNode<fcl::OBBf>) + sizeof(unsigned));
}

namespace {

// FCL's model of the mesh moved by −center.
template <class S>
std::shared_ptr<fcl::BVHModel<fcl::OBB<S>>> mesh_bvh(
    const Mesh& mesh, const Eigen::Vector3d& center = Eigen::Vector3d::Zero()) {
  auto model = std::make_shared<fcl::BVHModel<fcl::OBB<S>>>();
  model->bv_fitter = std::make_shared<ObbFitter<S>>();
  std::vector<fcl::Vector3<S>> vertices;
  vertices.reserve(mesh.vertices.size());
  for (const Eigen::Vector3d& v : mesh.vertices) vertices.push_back((v - center).cast<S>());
  std::vector<fcl::Triangle> triangles;
  triangles.reserve(mesh.faces.size());
  for (const Face& f : mesh.faces) triangles.emplace_back(f[0], f[1], f[2]);
  model->beginModel(int(triangles.size()), int(vertices.size()));
  model->addSubModel(vertices, triangles);
  model->endModel();
  return model;
}

template <class S>
bool collide(const fcl::CollisionGeometry<S>* a, const fcl::Transform3<S>& X_a,
             const fcl::CollisionGeometry<S>* b, const fcl::Transform3<S>& X_b) {
  fcl::CollisionRequest<S> request;  // one contact is enough: we only ask whether
  fcl::CollisionResult<S> result;
  fcl::collide(a, X_a, b, X_b, request, result);
  return result.isCollision();
}

}  // namespace

std::array<GripperBox, 3> gripper_boxes(const GripperParams& g, double opening, double inset,
                                        double sweep) {
  std::array<GripperBox, 3> boxes;
  const double z_tip = g.pad_length / 2, z_root = g.pad_length / 2 - g.finger_length;
  for (int i = 0; i < 2; ++i) {
    const int k = i == 0 ? 1 : -1;
    const double x0 = opening / 2 + inset, x1 = opening / 2 + g.finger_thickness;
    const double z0 = z_root - sweep, z1 = z_tip;
    boxes[i].size = {std::max(x1 - x0, 1e-6), g.pad_width, z1 - z0};
    boxes[i].X_GB.translation() = Eigen::Vector3d(k * (x0 + x1) / 2, 0, (z0 + z1) / 2);
  }
  const double z0 = z_root - g.palm_size[2] - sweep, z1 = z_root;
  boxes[2].size = {g.palm_size[0], g.palm_size[1], z1 - z0};
  boxes[2].X_GB.translation() = Eigen::Vector3d(0, 0, (z0 + z1) / 2);
  return boxes;
}

std::shared_ptr<const ObjectCollisionModel> make_object_collision_model(const Mesh& mesh) {
  auto model = std::make_shared<ObjectCollisionModel>();
  model->center = normalized_frame(mesh).center;  // its box's centre
  model->bvh = mesh_bvh<float>(mesh, model->center);
  return model;
}

std::shared_ptr<const SceneCollisionModel> make_scene_collision_model(const Scene& scene) {
  if (scene.obstacles.empty()) return nullptr;
  auto model = std::make_shared<SceneCollisionModel>();
  for (const Obstacle& o : scene.obstacles) {
    SceneCollisionModel::Entry e;
    if (const auto* plane = std::get_if<ObstaclePlane>(&o)) {
      // FCL's half-space is n·x ≤ d: the solid side, behind the normal.
      const Eigen::Vector3d n = plane->normal_W.normalized();
      e.geometry = std::make_shared<fcl::Halfspaced>(n, n.dot(plane->point_W));
    } else if (const auto* box = std::get_if<ObstacleBox>(&o)) {
      e.geometry = std::make_shared<fcl::Boxd>(box->size.x(), box->size.y(), box->size.z());
      e.X_WE = box->X_WB;
    } else if (const auto* mesh = std::get_if<ObstacleMesh>(&o)) {
      e.geometry = mesh_bvh<double>(*mesh->mesh_W);
    }
    model->obstacles.push_back(std::move(e));
  }
  return model;
}

namespace {

// The gripper's boxes for a grasp of width W: at the grasp (the fingers' rigid faces
// behind the pads' soft layer) and on the approach (open at W + 2·clearance, at most
// the stroke, swept back to pregrasp).
struct GraspBoxes {
  std::array<GripperBox, 3> at_grasp, approach;
};
GraspBoxes grasp_boxes(double width, const GripperParams& g) {
  // The pads' soft layer is pressed closing_depth into the object; the rigid finger
  // starts a little behind the pad face.
  constexpr double kSoftLayer = 0.0005;
  const double open = std::min(width + 2 * g.clearance, g.max_opening);
  return {gripper_boxes(g, width, kSoftLayer, 0), gripper_boxes(g, open, 0, g.pregrasp_distance)};
}

template <class S>
fcl::Box<S> box_geometry(const GripperBox& b) {
  return fcl::Box<S>(S(b.size.x()), S(b.size.y()), S(b.size.z()));
}

CollisionPart object_part(const ObjectCollisionModel& object, const TriangleBvh& object_bvh,
                          const Eigen::Isometry3d& X_OG, const GraspBoxes& boxes) {
  const fcl::Transform3f identity = fcl::Transform3f::Identity();
  for (int i = 0; i < 3; ++i) {
    const fcl::Boxf box = box_geometry<float>(boxes.at_grasp[i]);
    const fcl::Transform3f X = object.in_model(X_OG * boxes.at_grasp[i].X_GB);
    if (collide<float>(&box, X, object.bvh.get(), identity))
      return i < 2 ? CollisionPart::finger_at_grasp : CollisionPart::palm_at_grasp;
  }
  for (const GripperBox& b : boxes.at_grasp) {
    const Eigen::Vector3d center = X_OG * b.X_GB.translation();
    if (inside_mesh(object_bvh, center, X_OG.linear().col(2))) return CollisionPart::contained;
  }
  for (const GripperBox& b : boxes.approach) {
    const fcl::Boxf box = box_geometry<float>(b);
    const fcl::Transform3f X = object.in_model(X_OG * b.X_GB);
    if (collide<float>(&box, X, object.bvh.get(), identity)) return CollisionPart::approach;
  }
  return CollisionPart::none;
}

bool obstacle_part(const SceneCollisionModel* scene, const Eigen::Isometry3d& X_WO,
                   const Eigen::Isometry3d& X_OG, const GraspBoxes& boxes) {
  if (!scene) return false;
  const Eigen::Isometry3d X_WG = X_WO * X_OG;
  for (const auto* set : {&boxes.at_grasp, &boxes.approach})
    for (const GripperBox& b : *set) {
      const fcl::Boxd box = box_geometry<double>(b);
      const fcl::Transform3d X_WB = X_WG * b.X_GB;
      for (const auto& e : scene->obstacles)
        if (collide<double>(&box, X_WB, e.geometry.get(), e.X_WE)) return true;
    }
  return false;
}

}  // namespace

bool meets_obstacle(const SceneCollisionModel* scene, const Eigen::Isometry3d& X_WO,
                    const Eigen::Isometry3d& X_OG, double width, const GripperParams& g) {
  return obstacle_part(scene, X_WO, X_OG, grasp_boxes(width, g));
}

bool meets_object(const ObjectCollisionModel& object, const TriangleBvh& object_bvh,
                  const Eigen::Isometry3d& X_OG, double width, const GripperParams& g) {
  return object_part(object, object_bvh, X_OG, grasp_boxes(width, g)) != CollisionPart::none;
}

bool palm_blocks_every_width(const ObjectCollisionModel& object, const SceneCollisionModel* scene,
                             const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_OG,
                             const GripperParams& g) {
  // A contact that passes re-centres the pose by s = (t₁ − t₀)/2 along x_G with both
  // first touches t > 0 and a width 2·start − t₀ − t₁ of at least min_opening + 2δ:
  // |s| < start − min_opening/2 − δ. The palm swept back to pregrasp (a box of every
  // approach) at every such s holds the slab they share.
  const double s_max = g.max_opening / 2 - g.min_opening / 2 - g.closing_depth + 1e-9;
  GripperBox slab = gripper_boxes(g, g.max_opening, 0, g.pregrasp_distance)[2];
  slab.size.x() -= 2 * s_max;
  if (!(slab.size.x() > 0)) return false;
  const fcl::Boxf box = box_geometry<float>(slab);
  if (collide<float>(&box, object.in_model(X_OG * slab.X_GB), object.bvh.get(),
                     fcl::Transform3f::Identity()))
    return true;
  if (!scene) return false;
  const fcl::Boxd box_d = box_geometry<double>(slab);
  const fcl::Transform3d X_WB = X_WO * X_OG * slab.X_GB;
  for (const auto& e : scene->obstacles)
    if (collide<double>(&box_d, X_WB, e.geometry.get(), e.X_WE)) return true;
  return false;
}

CollisionPart first_collision(const ObjectCollisionModel& object, const TriangleBvh& object_bvh,
                              const SceneCollisionModel* scene, const Eigen::Isometry3d& X_WO,
                              const Eigen::Isometry3d& X_OG, double width, const GripperParams& g) {
  const GraspBoxes boxes = grasp_boxes(width, g);
  if (obstacle_part(scene, X_WO, X_OG, boxes)) return CollisionPart::obstacle;
  return object_part(object, object_bvh, X_OG, boxes);
}

RejectReason check_collisions(const ObjectCollisionModel& object, const TriangleBvh& object_bvh,
                              const SceneCollisionModel* scene, const Eigen::Isometry3d& X_WO,
                              const Eigen::Isometry3d& X_OG, double width, const GripperParams& g) {
  switch (first_collision(object, object_bvh, scene, X_WO, X_OG, width, g)) {
    case CollisionPart::none:
      return RejectReason::none;
    case CollisionPart::obstacle:
      return RejectReason::obstacle;
    default:
      return RejectReason::collision;
  }
}

}  // namespace quadgrasp
