#include "core/planning/evaluation_cache.h"

#include <iterator>

#include "core/mechanics/stability.h"

namespace quadgrasp {
namespace {

template <class T>
void put(std::string& key, const T& v) {
  key.append(reinterpret_cast<const char*>(&v), sizeof v);
}

// The fields evaluate_grasp() reads but the friction, which only scales the index.
std::string pads_key(const GripperParams& g) {
  std::string key;
  for (double v : {g.max_opening, g.min_opening, g.pad_width, g.pad_length, g.closing_depth})
    put(key, v);
  return key;
}

// An evaluation made with another friction, as evaluate_grasp() makes it with g's: the
// same contacts, the index from the same function of them.
GraspEvaluation with_friction(GraspEvaluation e, const GripperParams& g) {
  if (e.reject == RejectReason::none)
    e.stability_index = stability_index(g.friction, e.contacts[0].e_n, e.contacts[1].e_n);
  return e;
}

std::string pose_key(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s, int level,
                     const PadSampling& sampling) {
  std::string key;
  const Eigen::Matrix<double, 3, 4> X = X_OG.matrix().topRows<3>();
  for (int i = 0; i < 12; ++i) put(key, X(i));
  put(key, int32_t(s.model)), put(key, int32_t(sampling.coarse_spans));
  put(key, int32_t(sampling.fine_cells));
  put(key, int32_t(s.target_clusters.empty() ? -1 : level));
  put(key, int32_t(s.target_clusters.size()));
  for (int32_t c : s.target_clusters) put(key, c);
  if (s.ccp) {
    put(key, s.ccp_cluster);
    for (int i = 0; i < 3; ++i) put(key, s.ccp->point[i]), put(key, s.ccp->normal[i]);
  }
  return key;
}

// What one entry holds: its key, its value and the hash map's node and bucket.
size_t entry_bytes(const std::string& key) {
  return key.capacity() + sizeof(std::pair<const std::string, GraspEvaluation>) + 4 * sizeof(void*);
}

}  // namespace

GraspEvaluation EvaluationCache::evaluate(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s,
                                          int level, const GripperParams& gripper,
                                          const PadSampling& sampling) {
  std::string g = pads_key(gripper);
  std::string key = pose_key(X_OG, s, level, sampling);
  {
    std::lock_guard lock(mutex_);
    for (const Table& t : tables_) {
      if (t.gripper_key != g) continue;
      const auto it = t.entries.find(key);
      if (it != t.entries.end()) return with_friction(it->second, gripper);
      break;
    }
  }
  GraspEvaluation e = evaluate_grasp(X_OG, s, gripper, sampling);
  std::lock_guard lock(mutex_);
  auto table = tables_.begin();
  while (table != tables_.end() && table->gripper_key != g) ++table;
  if (table == tables_.end()) {
    if (tables_.size() == kTables) bytes_ -= tables_.back().bytes, tables_.pop_back();
    tables_.push_front(Table{std::move(g), {}, 0});
    table = tables_.begin();
    table->bytes = sizeof(Table) + table->gripper_key.capacity();
    bytes_ += table->bytes;
  } else if (table != tables_.begin()) {
    tables_.splice(tables_.begin(), tables_, table);
  }
  const size_t more = entry_bytes(key);
  if (table->bytes + more <= kTableBytes && table->entries.emplace(std::move(key), e).second)
    table->bytes += more, bytes_ += more;
  return e;
}

size_t EvaluationCache::bytes() const {
  std::lock_guard lock(mutex_);
  return bytes_;
}

}  // namespace quadgrasp
