// The planning pipeline (DESIGN §1.4-1.6, §2): candidates → contact → refinement →
// (collision: the next stage) → scoring → ranking, spread over a worker pool.
//
// A PlanningContext holds what does not depend on the gripper: the mesh, its
// segmentation, the BVHs (rays, FCL), the quadric model's refit frame (the moments of
// the faces a plan refits are computed as asked for: FaceMoments, kept only for the mesh
// planned last, kept_face_moments()), the face → cluster map of every
// level and the mass properties. Build it once per mesh (it is what the server caches)
// and share it: plan() and score() only read it.
//
// Cheap rejections run first. Every candidate's pads are closed at its seed pose
// (no_contact, off_target, width); a survivor whose palm or finger roots hit the
// object or an obstacle backs off along −z_G (DESIGN §1.4) until the whole gripper is
// clear, or is rejected (collision, obstacle). Every survivor is refined by sliding
// along y_G (the pad-width direction: a waist's axis) to maximise the index, staying
// collision-free. Candidate steps run on the pool.
//
// Two models (issue 11): the contact model (PlanOptions::contact_model, the quadric
// one by default) ranks the seeds and refines them; every returned grasp's figures
// (contacts, e_n, index, and so its rank) come from the final model, the mesh contact
// model (grasp_figures.h), as score() computes them. The refined survivors by
// decreasing contact-model index, ties by candidate order, lose those within
// same_grasp_pose() of a better one (repeats); every one left is evaluated again on
// the mesh at its refined pose (and the collision filter again at the re-centred
// pose), in parallel: one that is now rejected (off_target, no_contact, degenerate,
// collision) is counted and dropped. With contact_model mesh the refined evaluation
// is the final one. (All of them, not a block at the top: on the shipped bottle and
// the real scans there are 20-40, one mesh evaluation each, and a grasp the quadric
// model underrates by a third still finds its place.)
//
// One ranking of those, whatever max_grasps is, by rank_by, ties by candidate index:
//   stability_index  decreasing (the default)
//   robust_index     decreasing; evaluated lazily down the index ranking, which bounds
//                    it (robust_index ≤ stability_index), so exactly the order of all
//   required_grip_force  increasing, +inf last (needs FigureOptions::load)
//   epsilon          decreasing
// A key the ranking needs is computed for every grasp ranked (robust_index: as far as
// the bound requires); the other figures only for the grasps returned. Down the
// ranking a grasp is kept unless it is too close to one kept before it
// (min_separation: TCPs nearer than position AND rotation angle below angle, through
// the gripper's half-turn symmetry; counted in stats.duplicates) or has epsilon 0 (not
// force closure: counted in rejected[not_force_closure] and skipped unless
// allow_non_force_closure), until max_grasps are kept. So the answer for N grasps is
// the first N of the answer for any larger N, and byte-identical on any number of
// workers and run after run (no figure depends on which thread computed it); the
// counts cover only the grasps ranked above the last one returned.
//
// A grasp's source says what its pads hold at the returned pose: a constriction whose
// refined pads press only one of its two clusters (under 2 % of the pressed
// indentation on the other, sampled on the mesh under each pad) is relabelled to that
// cluster, with that cluster's type (ellipsoid, elliptic_cylinder or
// one_sheet_hyperboloid) and no ccp; its figures are those computed at the pose.
//
// Figures besides the index (FigureOptions, grasp_figures.h): epsilon; with a load, the
// grip force each pad needs; with a pose tolerance (2 mm, 0.05 rad by default), the
// worst index (and force) over 8 perturbed poses: ±position along y_G and z_G, ±angle
// about x_G and y_G, each closed again on the mesh without a target or collision check,
// its pads sampled more coarsely (a third of the cost, within 1 % on the bottle).
#pragma once

#include <Eigen/Geometry>
#include <limits>
#include <map>
#include <memory>
#include <optional>
#include <string_view>
#include <vector>

#include "core/common/deadline.h"
#include "core/common/mesh.h"
#include "core/common/thread_pool.h"
#include "core/geometry/ray_surfaces.h"
#include "core/grasp/candidates.h"
#include "core/grasp/grasp_evaluation.h"
#include "core/grasp/gripper.h"
#include "core/mechanics/stability.h"
#include "core/planning/collision_filter.h"
#include "core/planning/scene.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp {

struct PlanMemo;        // recent plan results of one mesh, by their options (planner.cc)
class EvaluationCache;  // contact evaluations remembered across plans (evaluation_cache.h)

struct PlanningContext {
  const Mesh* mesh = nullptr;
  const Segmentation* segmentation = nullptr;
  MeshRaySurface mesh_surface;
  RefitFrame refit;  // for the quadric model's refit (FaceMoments: kept_face_moments())
  // The ray BVH's leaf order, which the refit's FaceMoments keep the faces in (8 B a
  // face; null keeps them in face order). Made with mesh_surface; shared by copies.
  std::shared_ptr<const FaceOrder> face_order;
  std::shared_ptr<const ObjectCollisionModel> collision;  // FCL's BVH of the object
  std::vector<std::vector<int32_t>> cluster_of_face;      // per level
  MassProperties mass;
  // plan() is a pure function of the context and its options: the last 32 results
  // are kept, so a fleet asking the same question again gets it answered at once.
  // Thread-safe; shared by copies of the context. Its size: plan_memo_bytes().
  std::shared_ptr<PlanMemo> memo;
  // plan() also remembers its contact evaluations and whether the gripper meets the
  // object, so that a plan with the same gripper and another scene, object pose, load or
  // ranking recomputes only its obstacle checks and figures (evaluation_cache.h). Made by
  // attach_segmentation() (the key names its cluster ids); shared by copies; counted in
  // plan_memo_bytes().
  std::shared_ptr<EvaluationCache> evaluations;
};
// Keeps pointers to mesh and segmentation: they must outlive the context.
PlanningContext make_planning_context(const Mesh& mesh, const Segmentation& segmentation);
// The same in two steps, so that the structures of the mesh alone (its BVH, refit frame,
// FCL model and mass: most of the cost) can be built while segment() runs: the first
// leaves segmentation and cluster_of_face unset, the second sets them.
// On two threads by default (FCL's tree on one, the rest on the caller's); on one when
// the caller runs other work beside it (the server segments the mesh meanwhile: two
// threads on two cores are faster than three).
enum class StructureThreads { one, two };
PlanningContext make_mesh_structures(const Mesh& mesh,
                                     StructureThreads threads = StructureThreads::two);
void attach_segmentation(PlanningContext& context, const Segmentation& segmentation);

// The object's weight as a load on the grasp (issue 11): mass and centre of mass in the
// object frame O, gravity in the world frame W (rotated into O through the scene's
// object pose). Resolved by the caller (mass from density × volume, the centre of mass
// from the mesh's volume centroid when none is given).
struct ObjectLoad {
  double mass_kg = 0;
  Eigen::Vector3d p_OOcm = Eigen::Vector3d::Zero();
  Eigen::Vector3d gravity_W = Eigen::Vector3d(0, 0, -9.81);  // m/s²
};

// The pose error a robot may make: the robust figures are the worst over a fixed set of
// perturbed poses within it (planner.cc documents the set).
struct PoseTolerance {
  double position_m = 0.002;
  double angle_rad = 0.05;
};

// Two returned grasps are never closer than this (compared through the gripper's
// symmetry: the half turn about the approach is the same grasp).
struct MinSeparation {
  double position_m = 0.005;
  double angle_rad = 0.2617993877991494;  // 15°
};

enum class RankBy { stability_index, robust_index, required_grip_force, epsilon };
std::string_view to_string(RankBy rank_by);

// What a grasp's figures are computed with besides its contacts: plan() and score().
struct FigureOptions {
  std::optional<ObjectLoad> load;                                 // none: no grip force figures
  std::optional<PoseTolerance> pose_tolerance = PoseTolerance{};  // none: no robust figures
};

struct PlanOptions {
  GripperParams gripper;
  size_t max_grasps = 10;
  ContactModelKind contact_model = ContactModelKind::quadric;
  bool allow_non_force_closure = false;  // also return grasps with epsilon 0
  Deadline deadline;
  Scene scene;  // object pose and obstacles; the default: no obstacle, W = O
  FigureOptions figures;
  RankBy rank_by = RankBy::stability_index;
  MinSeparation min_separation;
};

struct Grasp {
  int id = 0, rank = 0;
  std::optional<GraspSource> source;
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  double width_m = 0;
  std::array<PadContact, 2> contacts;  // [0]: finger at +x_G, [1]: at −x_G
  double stability_index = 0;          // m
  double epsilon = 0;                  // dimensionless
  // With FigureOptions::load: the grip force each pad must press with (newtons) to hold
  // the weight at this pose (+inf: no force does); with a pose tolerance as well, the
  // worst over the perturbed poses.
  std::optional<double> required_grip_force_N;
  std::optional<double> robust_required_grip_force_N;
  // With FigureOptions::pose_tolerance: the worst stability index over the perturbed
  // poses (m), never above stability_index.
  std::optional<double> robust_index;
};

struct PlanStats {
  size_t candidates = 0, returned = 0;
  std::map<RejectReason, size_t> rejected;  // width, ..., not_force_closure (see above)
  // Repeated candidates, refined poses within same_grasp_pose() of a better one, and
  // grasps dropped for min_separation (down to the last one returned).
  size_t duplicates = 0;
  size_t refined = 0;  // every survivor of the seed checks
  // Of the seeds rejected for width, those the pads closed on but too thin (too_thin():
  // under min_opening + 2·closing_depth), and the least width they closed to (m).
  size_t too_thin = 0;
  double thinnest_m = std::numeric_limits<double>::infinity();
};

struct PlanResult {
  std::vector<Grasp> grasps;  // in rank order (PlanOptions::rank_by)
  PlanStats stats;
};

PlanResult plan(const PlanningContext& context, const PlanOptions& options,
                ThreadPool* pool = nullptr);
// The same without looking in or filling the context's memo or its evaluation cache
// (benchmarks, tests): every figure computed again.
PlanResult plan_uncached(const PlanningContext& context, const PlanOptions& options,
                         ThreadPool* pool = nullptr);
// What the context's memo and evaluation cache hold now, in bytes (the results by
// capacity, the evaluations with their keys; 0 without them). It grows with each plan,
// up to 32 results and 2 MiB of evaluations; the server's cache charges it to the entry
// that holds the context. Thread-safe.
size_t plan_memo_bytes(const PlanningContext& context);
// How many faces' moments (FaceMoments, 328 B each) the context keeps for its next plan:
// those its plans have computed, while it is the context planned last in the process (a
// plan on another releases them), for meshes of up to 64 MiB of moments (~200k faces).
// Outside plan_memo_bytes(): at most one mesh's, whatever the cache holds (the order they
// are kept in is the context's face_order). Thread-safe.
size_t kept_face_moments(const PlanningContext& context);
// The bytes the process keeps that way (the room for every face of that one mesh), for
// the server's metrics: 0 once that context is gone. Thread-safe.
size_t kept_face_moments_bytes();

// Score one pose. With a source (as a plan answer gives it) the pads are judged against
// its target; without one, each pad against whatever it touches first. `reject` tells
// why a pose has no grasp. The figures are the final model's (the mesh contact model,
// whatever `model` says: it names the model a plan ranked with), with every figure
// FigureOptions asks for, so scoring a plan's grasp (pose, source, the same gripper and
// figure options) gives its figures back.
struct ScoreResult {
  RejectReason reject = RejectReason::none;
  Grasp grasp;
};
ScoreResult score(const PlanningContext& context, const Eigen::Isometry3d& X_OG,
                  const std::optional<GraspSource>& source, const GripperParams& gripper,
                  ContactModelKind model, const Scene& scene = {},
                  const FigureOptions& figures = {});

}  // namespace quadgrasp
