// Contact evaluations of one mesh remembered across plans (issue 12).
//
// A fleet asks the same object again with another scene: a table at another height,
// another object pose, another load or ranking. The gripper is the same, so the plan
// generates the same candidates and evaluates the same poses (X_OG, metres) on the
// same surfaces; only the obstacle checks and the figures that depend on the world
// (grip force) differ. evaluate() answers evaluate_grasp() for a pose it has seen with
// the same pads, surfaces and sampling from memory, bit for bit what computing it again
// gives (a pose and its half turn about x_G are one entry, as evaluate_grasp() gives
// them one evaluation); object_collision() likewise remembers whether the gripper meets
// the object at a pose and width (FCL's tree: the costliest part of a plan whose
// contacts are remembered). So a plan through the cache is byte-identical to one
// without it.
//
// The tables' keys are exact bytes; an entry's key is a 128-bit digest of its exact
// bytes, keyed by numbers drawn at random when the process starts (evaluation_cache.cc):
// of n entries, two share a digest with a chance under n²·2⁻¹¹², whatever the meshes and
// grippers asked about. A contact's value keeps the evaluation's numbers and no more
// (248 B of a GraspEvaluation's 400: the pose's rotation is the one asked for). Contacts:
// the pads (max and min opening, pad width and length, closing depth: the gripper fields
// evaluate_grasp() reads; a table per pads), the pose's 12 numbers, the contact model,
// the sampling, the target (level, clusters, cutting plane). The friction only scales
// the index, μ·(e_n,1 + e_n,2): a remembered evaluation gets its index again from the
// request's friction, by the same function, so a hand with other fingers, palm,
// clearance or friction but the same pads shares them (evaluation_cache_test.cc checks
// that evaluate_grasp() reads no other field).
// Collisions: every gripper field (a table per gripper), the pose, the width.
// Bounded: per kind, the tables of the 8 most recently used pads or grippers (a fleet
// with several hands asks with each in turn), each growing to at most 1 MiB, all of
// them to at most 4 MiB: the least recently used tables go first (a plan on the
// shipped 10k-face bottle fills ~0.2 MiB of contacts and collisions). bytes()
// is charged to the server's mesh cache with the plan memo.
// Thread-safe: a value is computed outside the lock, so two workers may compute one
// pose at once (the same answer).
#pragma once

#include <cstdint>
#include <functional>
#include <list>
#include <mutex>
#include <string>
#include <unordered_map>

#include "core/grasp/grasp_evaluation.h"
#include "core/grasp/gripper.h"

namespace quadgrasp {

class EvaluationCache {
 public:
  static constexpr size_t kTables = 8;                    // per kind
  static constexpr size_t kTableBytes = size_t(1) << 20;  // each table
  static constexpr size_t kKindBytes = size_t(4) << 20;   // all the tables of a kind

  // evaluate_grasp(X_OG, s, gripper, sampling); `level` is the segmentation level whose
  // cluster ids s.target_clusters name (any number when there is no target).
  GraspEvaluation evaluate(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s, int level,
                           const GripperParams& gripper, const PadSampling& sampling = {});
  // Whether the gripper at X_OG, closed to width_m, meets the object (no obstacle: that
  // part depends on the scene), as object_collides() computes it when it is not known.
  // Keyed by every gripper field, the pose and the width.
  bool object_collision(const Eigen::Isometry3d& X_OG, double width_m, const GripperParams& gripper,
                        const std::function<bool()>& object_collides);
  size_t bytes() const;

  // An entry's key: the digest of its exact bytes.
  struct Key {
    uint64_t a = 0, b = 0;
    bool operator==(const Key&) const = default;
  };
  // What a contact evaluation is kept as: every number of it but the pose's rotation
  // (evaluate_grasp() keeps the asked one's).
  struct StoredContact {
    double first_touch_m, force_integral_m3, e_n, area, cop_y_m, cop_z_m;
    double p_OC[3], n_O[3];  // as PadContact's: O, metres and unit
    int32_t regions;
    uint8_t touched, condition, stress_model;
  };
  struct StoredEvaluation {
    double p_OG[3];  // the re-centred pose's origin, O, metres
    double width_m, stability_index;
    StoredContact contacts[2];
    uint8_t reject;
  };

 private:
  struct KeyHash {
    size_t operator()(const Key& k) const noexcept { return size_t(k.a); }
  };
  // Values by an outer key (the gripper's part that matters) and an inner one (the
  // pose's), the kTables most recently used outer keys kept, each table at most
  // kTableBytes, all of them at most kKindBytes (the least recently used dropped, never
  // the one just used). Not locked itself.
  template <class V>
  class Tables {
   public:
    const V* find(const std::string& outer, const Key& inner) const;
    // Stores the value unless its table is full, then drops the least recently used
    // tables while the kind holds more than kKindBytes.
    void insert(std::string outer, const Key& inner, const V& value);
    size_t bytes() const { return bytes_; }

   private:
    struct Table {
      std::string key;
      std::unordered_map<Key, V, KeyHash> entries;
      size_t bytes = 0;
    };
    std::list<Table> tables_;  // the most recently used first
    size_t bytes_ = 0;
  };
  mutable std::mutex mutex_;
  Tables<StoredEvaluation> contacts_;
  Tables<bool> collisions_;
};

}  // namespace quadgrasp
