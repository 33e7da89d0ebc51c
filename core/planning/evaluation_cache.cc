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

// The pose's 12 numbers: R_OG and p_OG.
void put_pose(std::string& key, const Eigen::Isometry3d& X_OG) {
  const Eigen::Matrix<double, 3, 4> X = X_OG.matrix().topRows<3>();
  for (int i = 0; i < 12; ++i) put(key, X(i));
}

std::string pose_key(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s, int level,
                     const PadSampling& sampling) {
  std::string key;
  put_pose(key, X_OG);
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

std::string gripper_key(const GripperParams& g) {
  std::string key;
  for (const GripperField& f : gripper_fields()) {
    const double* v = f.values(g);
    for (int i = 0; i < f.count(); ++i) put(key, v[i]);
  }
  return key;
}

}  // namespace

template <class V>
const V* EvaluationCache::Tables<V>::find(const std::string& outer,
                                          const std::string& inner) const {
  for (const Table& t : tables_) {
    if (t.key != outer) continue;
    const auto it = t.entries.find(inner);
    return it == t.entries.end() ? nullptr : &it->second;
  }
  return nullptr;
}

template <class V>
void EvaluationCache::Tables<V>::insert(std::string outer, std::string inner, const V& value) {
  auto table = tables_.begin();
  while (table != tables_.end() && table->key != outer) ++table;
  if (table == tables_.end()) {
    if (tables_.size() == kTables) bytes_ -= tables_.back().bytes, tables_.pop_back();
    tables_.push_front(Table{std::move(outer), {}, 0});
    table = tables_.begin();
    table->bytes = sizeof(Table) + table->key.capacity();
    bytes_ += table->bytes;
  } else if (table != tables_.begin()) {
    tables_.splice(tables_.begin(), tables_, table);
  }
  // The entry: its key, its value and the hash map's node and bucket.
  const size_t more =
      inner.capacity() + sizeof(std::pair<const std::string, V>) + 4 * sizeof(void*);
  if (table->bytes + more <= kTableBytes && table->entries.emplace(std::move(inner), value).second)
    table->bytes += more, bytes_ += more;
  while (bytes_ > kKindBytes && tables_.size() > 1)  // the front one is the one just used
    bytes_ -= tables_.back().bytes, tables_.pop_back();
}

GraspEvaluation EvaluationCache::evaluate(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s,
                                          int level, const GripperParams& gripper,
                                          const PadSampling& sampling) {
  std::string outer = pads_key(gripper), inner = pose_key(X_OG, s, level, sampling);
  {
    std::lock_guard lock(mutex_);
    if (const GraspEvaluation* e = contacts_.find(outer, inner)) return with_friction(*e, gripper);
  }
  const GraspEvaluation e = evaluate_grasp(X_OG, s, gripper, sampling);
  std::lock_guard lock(mutex_);
  contacts_.insert(std::move(outer), std::move(inner), e);
  return e;
}

bool EvaluationCache::object_collision(const Eigen::Isometry3d& X_OG, double width_m,
                                       const GripperParams& gripper,
                                       const std::function<bool()>& object_collides) {
  std::string outer = gripper_key(gripper), inner;
  put_pose(inner, X_OG);
  put(inner, width_m);
  {
    std::lock_guard lock(mutex_);
    if (const bool* hit = collisions_.find(outer, inner)) return *hit;
  }
  const bool hit = object_collides();
  std::lock_guard lock(mutex_);
  collisions_.insert(std::move(outer), std::move(inner), hit);
  return hit;
}

size_t EvaluationCache::bytes() const {
  std::lock_guard lock(mutex_);
  return contacts_.bytes() + collisions_.bytes();
}

}  // namespace quadgrasp
