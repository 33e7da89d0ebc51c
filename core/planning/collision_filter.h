// Collision filter (DESIGN §1.6, §3): is a grasp executable in its scene?
//
// The gripper is three rigid boxes in the grasp frame G: two fingers and a palm, placed
// as DESIGN §3 says for an opening W. A grasp of width W (first-touch planes) is kept
// only if
//   - at the grasp, neither finger (its inner face 0.5 mm behind the pad, where the soft
//     layer ends) nor the palm touches the object, and none of them lies wholly inside
//     it (FCL sees a mesh as a surface, so containment is checked apart, by ray parity);
//   - on the approach, the fingers standing open at W + 2·clearance (at most the
//     stroke) and the palm, swept from pregrasp_distance back along −z_G to the grasp,
//     touch nothing of the object;
//   - no box, at the grasp or on the approach, meets an obstacle of the scene.
// The object's BVH is built once per mesh (ObjectCollisionModel, kept with the
// segmentation); the obstacles once per request (SceneCollisionModel). Both are
// immutable and thread-safe to query. FCL stays inside collision_filter.cc and the
// fitter of its tree (obb_fitter.h).
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <memory>

#include "core/common/mesh.h"
#include "core/geometry/triangle_bvh.h"
#include "core/grasp/grasp_evaluation.h"
#include "core/grasp/gripper.h"
#include "core/planning/scene.h"

namespace quadgrasp {

struct GripperBox {
  Eigen::Isometry3d X_GB = Eigen::Isometry3d::Identity();  // box centre and axes in G
  Eigen::Vector3d size = Eigen::Vector3d::Zero();          // full edge lengths, metres
};
// Fingers (k = +1, −1) for an opening between the pads' faces, each finger's inner
// face moved `inset_m` outwards; the palm; each box extended by `sweep_m` along −z_G
// (the volume it passes through coming in from pregrasp).
std::array<GripperBox, 3> gripper_boxes(const GripperParams& gripper, double opening_m,
                                        double inset_m = 0, double sweep_m = 0);

class ObjectCollisionModel;
class SceneCollisionModel;
std::shared_ptr<const ObjectCollisionModel> make_object_collision_model(const Mesh& mesh);
// The heap bytes the model holds: FCL's copies of the vertices and triangles, the 2F − 1
// tree nodes and primitive indices BVHModel::endModel() allocates for F faces, and the
// objects themselves (~180 B a face for OBB nodes in float).
size_t object_collision_model_bytes(const ObjectCollisionModel& model);
// Null when the scene has no obstacle.
std::shared_ptr<const SceneCollisionModel> make_scene_collision_model(const Scene& scene);

// collision (with the object) or obstacle, or none.
RejectReason check_collisions(const ObjectCollisionModel& object, const TriangleBvh& object_bvh,
                              const SceneCollisionModel* scene, const Eigen::Isometry3d& X_WO,
                              const Eigen::Isometry3d& X_OG, double width_m,
                              const GripperParams& gripper);

// The two halves of check_collisions(), which is obstacle when the first holds, else
// collision when the second does: a box (at the grasp or on the approach) meets an
// obstacle of the scene (none without one); the gripper meets the object (a box at the
// grasp or on the approach, or one lying inside it). The second does not depend on
// the scene: the planner remembers it per mesh (evaluation_cache.h).
bool meets_obstacle(const SceneCollisionModel* scene, const Eigen::Isometry3d& X_WO,
                    const Eigen::Isometry3d& X_OG, double width_m, const GripperParams& gripper);
bool meets_object(const ObjectCollisionModel& object, const TriangleBvh& object_bvh,
                  const Eigen::Isometry3d& X_OG, double width_m, const GripperParams& gripper);

// Whether the palm meets the object or an obstacle at X_OG whatever width and
// re-centring along x_G the pads' contact gives the grasp (evaluate_grasp()): then every
// grasp from X_OG is rejected as a collision or an obstacle, so its contact need not be
// computed. False says nothing.
bool palm_blocks_every_width(const ObjectCollisionModel& object, const SceneCollisionModel* scene,
                             const Eigen::Isometry3d& X_WO, const Eigen::Isometry3d& X_OG,
                             const GripperParams& gripper);

// Which part failed, for tests and diagnostics.
enum class CollisionPart { none, finger_at_grasp, palm_at_grasp, contained, approach, obstacle };
CollisionPart first_collision(const ObjectCollisionModel& object, const TriangleBvh& object_bvh,
                              const SceneCollisionModel* scene, const Eigen::Isometry3d& X_WO,
                              const Eigen::Isometry3d& X_OG, double width_m,
                              const GripperParams& gripper);

}  // namespace quadgrasp
