// The planning pipeline (DESIGN §1.4-1.6, §2): candidates → contact → refinement →
// (collision: the next stage) → scoring → ranking, spread over a worker pool.
//
// A PlanningContext holds what does not depend on the gripper: the mesh, its
// segmentation, the BVHs (rays, FCL), the per-face moments of the quadric model, the
// face → cluster map of every level and the mass properties. Build it once per mesh
// (it is what the server caches) and share it: plan() and score() only read it.
//
// Cheap rejections run first. Every candidate's pads are closed at its seed pose
// (no_contact, off_target, width); a survivor whose palm or finger roots hit the
// object or an obstacle backs off along −z_G (DESIGN §1.4) until the whole gripper is
// clear, or is rejected (collision, obstacle). Every survivor is refined by sliding
// along y_G (the pad-width direction: a waist's axis) to maximise the index, staying
// collision-free. Candidate steps run on the pool.
//
// One ranking, whatever max_grasps is: the refined survivors by decreasing index, ties
// by candidate order; a pose within same_grasp_pose() of a better one is dropped as a
// repeat. Down that ranking epsilon is computed until max_grasps grasps are kept; one
// with epsilon 0 (not force closure) is counted in rejected[not_force_closure] and
// skipped unless allow_non_force_closure. So the answer for N grasps is the first N of
// the answer for any larger N, and the same on any number of workers; the
// not_force_closure count covers only the grasps ranked above the last one returned.
//
// A grasp's source says what its pads hold at the returned pose: a constriction whose
// refined pads press only one of its two clusters (under 2 % of the pressed
// indentation on the other, sampled on the mesh under each pad) is relabelled to that
// cluster, with that cluster's type (ellipsoid, elliptic_cylinder or
// one_sheet_hyperboloid) and no ccp; its figures are those computed at the pose.
#pragma once

#include <Eigen/Geometry>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "core/common/deadline.h"
#include "core/common/mesh.h"
#include "core/common/thread_pool.h"
#include "core/geometry/ray_surfaces.h"
#include "core/mechanics/stability.h"
#include "core/planning/candidates.h"
#include "core/planning/collision_filter.h"
#include "core/planning/grasp_evaluation.h"
#include "core/planning/gripper.h"
#include "core/planning/scene.h"
#include "core/segmentation/segmentation.h"

namespace quadgrasp {

struct PlanMemo;  // recent plan results of one mesh, by their options (planner.cc)

struct PlanningContext {
  const Mesh* mesh = nullptr;
  const Segmentation* segmentation = nullptr;
  MeshRaySurface mesh_surface;
  FaceMoments face_moments;                               // for the quadric model's refit
  std::shared_ptr<const ObjectCollisionModel> collision;  // FCL's BVH of the object
  std::vector<std::vector<int32_t>> cluster_of_face;      // per level
  MassProperties mass;
  // plan() is a pure function of the context and its options: the last 32 results
  // are kept, so a fleet asking the same question again gets it answered at once.
  // Thread-safe; shared by copies of the context. Its size: plan_memo_bytes().
  std::shared_ptr<PlanMemo> memo;
};
// Keeps pointers to mesh and segmentation: they must outlive the context.
PlanningContext make_planning_context(const Mesh& mesh, const Segmentation& segmentation);

struct PlanOptions {
  GripperParams gripper;
  size_t max_grasps = 10;
  ContactModelKind contact_model = ContactModelKind::quadric;
  bool allow_non_force_closure = false;  // also return grasps with epsilon 0
  Deadline deadline;
  Scene scene;  // object pose and obstacles; the default: no obstacle, W = O
};

struct Grasp {
  int id = 0, rank = 0;
  std::optional<GraspSource> source;
  Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
  double width_m = 0;
  std::array<PadContact, 2> contacts;  // [0]: finger at +x_G, [1]: at −x_G
  double stability_index = 0;          // m
  double epsilon = 0;                  // dimensionless
};

struct PlanStats {
  size_t candidates = 0, returned = 0;
  std::map<RejectReason, size_t> rejected;  // width, ..., not_force_closure (see above)
  size_t duplicates = 0;
  size_t refined = 0;  // every survivor of the seed checks
};

struct PlanResult {
  std::vector<Grasp> grasps;  // by decreasing stability_index
  PlanStats stats;
};

PlanResult plan(const PlanningContext& context, const PlanOptions& options,
                ThreadPool* pool = nullptr);
// The same without looking in or filling the context's memo (benchmarks, tests).
PlanResult plan_uncached(const PlanningContext& context, const PlanOptions& options,
                         ThreadPool* pool = nullptr);
// What the context's memo holds now, in bytes (its results by capacity; 0 without a
// memo). It grows with each plan memoised, up to 32 results; the server's cache
// charges it to the entry that holds the context. Thread-safe.
size_t plan_memo_bytes(const PlanningContext& context);

// Score one pose. With a source (as a plan answer gives it) the pads are judged against
// its target; without one, each pad against whatever it touches first. `reject` tells
// why a pose has no grasp.
struct ScoreResult {
  RejectReason reject = RejectReason::none;
  Grasp grasp;
};
ScoreResult score(const PlanningContext& context, const Eigen::Isometry3d& X_OG,
                  const std::optional<GraspSource>& source, const GripperParams& gripper,
                  ContactModelKind model, const Scene& scene = {});

}  // namespace quadgrasp
