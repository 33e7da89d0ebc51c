// The figures of a grasp at its final pose (issue 11), computed the same way for
// plan() and score(), so that scoring a plan's grasp gives its numbers back.
//
// The final model is the mesh contact model (DESIGN §1.5: the reference the quadric
// model is checked against): a grasp's contacts, e_n and stability index come from
// evaluate_grasp() with GraspSurfaces::model = mesh, and everything below is computed
// from those contacts.
//   epsilon      Ferrari-Canny quality (stability.h), about the mesh's centre of mass
//   required grip force  the smallest force each pad must press with to hold the
//                object's weight (grip_force.h): the load is m·g rotated into the object
//                frame, force_O = R_WOᵀ · m · g_W, acting at p_OOcm; the contacts are the
//                pads' centres of pressure pushing along −n_O with their e_n
//   robust figures  the worst over the perturbed poses below and the nominal pose
// Perturbed poses, in the gripper frame G of the final pose X_OG (X_OG · Δ), within a
// PoseTolerance {p, a}: shifts of ±p along y_G (the pad width: a waist's axis) and
// along z_G (the approach: depth), and rotations of ±a about x_G (the closing axis: the
// pads turn in their plane) and about y_G (the closing axis tilts), about the TCP:
// 8 poses (no diagonal shifts, no turn about z_G). Each is closed again along its own
// x_G by evaluate_grasp() on the mesh model, its pads judged against whatever they
// touch (no target), collisions not checked (a robot's pose error is not a plan: the
// question is what the pads hold there). A pose that is rejected (no contact, width,
// degenerate) scores index 0 and needs an infinite force.
// Pure functions of their arguments; thread-safe.
#pragma once

#include <Eigen/Geometry>
#include <array>
#include <functional>
#include <optional>
#include <vector>

#include "core/common/thread_pool.h"
#include "core/planning/planner.h"

namespace quadgrasp {

// The surfaces a source's grasp is judged on (its target clusters, a constriction's
// cutting plane), with the given contact model; the quadric model needs `moments`
// (FaceMoments of c's mesh and refit frame), the mesh model none.
GraspSurfaces surfaces_for(const PlanningContext& c, const GraspSource& source,
                           ContactModelKind model, const FaceMoments* moments = nullptr);
// No target: each pad is judged on whatever it touches first.
GraspSurfaces untargeted_surfaces(const PlanningContext& c, ContactModelKind model,
                                  const FaceMoments* moments = nullptr);

// A grasp with the evaluation's pose, width, contacts and index; no other figure.
Grasp to_grasp(const GraspEvaluation& e, std::optional<GraspSource> source);

double epsilon_of(const PlanningContext& c, const Grasp& g, const GripperParams& gripper);

// The object's weight at the world pose X_WO held by these two pads (newtons; +inf when
// no force holds it).
double required_grip_force_of(const std::array<PadContact, 2>& contacts, const ObjectLoad& load,
                              const Eigen::Isometry3d& X_WO, double friction);

constexpr int kPerturbedPoses = 8;
// The set above, in a fixed order: +y, −y, +z, −z shifts, ±x, ±y rotations.
std::array<Eigen::Isometry3d, kPerturbedPoses> perturbed_poses(const Eigen::Isometry3d& X_OG,
                                                               const PoseTolerance& tolerance);

// Sets robust_index (and robust_required_grip_force_N with a load) of every grasp from
// its nominal figures (stability_index, required_grip_force_N: set them first) and its
// perturbed poses, all evaluated in parallel on the pool. Without
// figures.pose_tolerance it does nothing.
// The perturbed poses' evaluations go through `cache` when it is not null.
void add_robust_figures(const PlanningContext& c, const std::vector<Grasp*>& grasps,
                        const GripperParams& gripper, const FigureOptions& figures,
                        const Eigen::Isometry3d& X_WO, ThreadPool* pool,
                        EvaluationCache* cache = nullptr);

// evaluate_grasp() on the context's surfaces, through `cache` when it is not null (the
// same answer, remembered: evaluation_cache.h).
GraspEvaluation evaluate_contact(const PlanningContext& c, EvaluationCache* cache,
                                 const Eigen::Isometry3d& X_OG, const GraspSurfaces& s,
                                 const GripperParams& gripper, const PadSampling& sampling = {});

// The order to take n evaluations in on a pool, pose(i) being the i-th one's pose: the
// canonical poses (is_canonical_grasp_pose()) first, then the others, each part in
// index order. A pose's half turn shares its twin's evaluation through the cache, and
// twins are often neighbours (approach ±r₁): taken in index order, two workers would
// compute the pair at once. Every result is stored by its index, so no answer changes.
std::vector<size_t> canonical_first(size_t n, const std::function<Eigen::Isometry3d(size_t)>& pose);

// What a grasp's pads hold at its final pose: a constriction whose pads press only one
// of its two clusters is relabelled to that cluster (planner.h); any other source is
// returned as it is.
std::optional<GraspSource> held_source(const PlanningContext& c, const Eigen::Isometry3d& X_OG,
                                       const GraspSource& source, const GripperParams& gripper);

}  // namespace quadgrasp
