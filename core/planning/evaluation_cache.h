// Contact evaluations of one mesh remembered across plans (issue 12).
//
// A fleet asks the same object again with another scene: a table at another height,
// another object pose, another load or ranking. The gripper is the same, so the plan
// generates the same candidates and evaluates the same poses on the same surfaces;
// only the collision checks (and the figures that depend on the world: grip force)
// differ. evaluate() answers evaluate_grasp() for a pose it has seen with the same
// gripper, surfaces and sampling from memory, bit for bit what computing it again
// gives, so a plan through the cache is byte-identical to one without it.
//
// The key is exact bytes: the pads (max and min opening, pad width and length, closing
// depth: the gripper fields evaluate_grasp() reads; a table per pads), the pose's 12
// numbers, the contact model, the sampling, the target (level, clusters, cutting
// plane). The friction only scales the index, μ·(e_n,1 + e_n,2): a remembered
// evaluation gets its index again from the request's friction, by the same function.
// So a hand with other fingers, palm, clearance or friction but the same pads shares
// the evaluations too (evaluation_cache_test.cc checks that evaluate_grasp() reads no
// other field). Bounded: the tables of the 2 most recently used pads, each growing to at
// most 1 MiB (a plan on the shipped 19k-face bottle fills ~0.5 MiB); bytes() is
// charged to the server's mesh cache with the plan memo. Thread-safe: the evaluation
// runs outside the lock, so two workers may compute one pose at once (the same answer).
#pragma once

#include <list>
#include <mutex>
#include <string>
#include <unordered_map>

#include "core/grasp/grasp_evaluation.h"
#include "core/grasp/gripper.h"

namespace quadgrasp {

class EvaluationCache {
 public:
  static constexpr size_t kTables = 2;
  static constexpr size_t kTableBytes = size_t(1) << 20;

  // evaluate_grasp(X_OG, s, gripper, sampling); `level` is the segmentation level whose
  // cluster ids s.target_clusters name (any number when there is no target).
  GraspEvaluation evaluate(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s, int level,
                           const GripperParams& gripper, const PadSampling& sampling = {});
  size_t bytes() const;

 private:
  struct Table {
    std::string gripper_key;
    std::unordered_map<std::string, GraspEvaluation> entries;
    size_t bytes = 0;
  };
  mutable std::mutex mutex_;
  std::list<Table> tables_;  // the most recently used first
  size_t bytes_ = 0;
};

}  // namespace quadgrasp
