// The final ranking of plan() (planner.h explains it): the grasps evaluated on the final
// model, ordered by PlanOptions::rank_by with ties by candidate index, kept down that
// order while they are force closure (unless allowed otherwise) and no closer than
// min_separation to a grasp kept before them.
// Thread-safe for distinct entries; the pool only speeds it up (the answer is the same
// on any number of workers).
#pragma once

#include <Eigen/Geometry>
#include <vector>

#include "core/common/thread_pool.h"
#include "core/planning/planner.h"

namespace quadgrasp {

// One grasp the ranking may return, at its final pose on the final model.
struct RankEntry {
  Grasp grasp;           // contacts and index; the other figures as the ranking fills them
  size_t candidate = 0;  // its candidate's index: the stable key that breaks ties
  bool has_epsilon = false, has_robust = false;
};

// The rotation angle (radians) between two grasp poses, through the gripper's symmetry:
// the smaller of the angles of R_AB and of R_AB turned a half turn about z_G (the
// fingers swapped).
double grasp_angle_rad(const Eigen::Isometry3d& X_OA, const Eigen::Isometry3d& X_OB);
// Too close: the TCPs nearer than position_m AND the rotation angle below angle_rad.
bool too_close(const Eigen::Isometry3d& X_OA, const Eigen::Isometry3d& X_OB,
               const MinSeparation& separation);

// Throws InputError (invalid_argument) for rank_by required_grip_force without a load,
// robust_index without a pose tolerance, or a tolerance, separation or load that is
// negative or not finite.
void validate_ranking(const PlanOptions& options);

// The indices of the kept entries in rank order (at most options.max_grasps), their
// epsilon set (and, with rank_by needing them, the figures of its key). Counts
// stats.duplicates (too close) and rejected[not_force_closure] down to the last kept.
// Throws as validate_ranking() does.
// The robust figures' evaluations go through `cache` when it is not null.
std::vector<size_t> rank_and_keep(const PlanningContext& c, const PlanOptions& options,
                                  std::vector<RankEntry>& entries, ThreadPool* pool,
                                  PlanStats& stats, EvaluationCache* cache = nullptr);

}  // namespace quadgrasp
