#include "core/planning/evaluation_cache.h"

#include <array>
#include <chrono>
#include <cstring>
#include <iterator>
#include <random>
#include <string_view>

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

// Two polynomial hashes of the bytes in 32-bit pieces (the length first), modulo the
// prime 2⁶¹ − 1, at points drawn at random when the process starts: two different byte
// strings of up to L pieces agree in one hash with a chance of at most (L + 1)/(2⁶¹ − 2)
// (the roots of their difference), in both with its square: under 2⁻¹¹¹ for a contact's
// key (~45 pieces), whatever the bytes, as long as they do not depend on the points.
constexpr uint64_t kPrime = (uint64_t(1) << 61) - 1;

uint64_t times_mod(uint64_t a, uint64_t b) {  // a·b mod kPrime, for a, b < kPrime
  const unsigned __int128 r = static_cast<unsigned __int128>(a) * b;
  const uint64_t s = (uint64_t(r) & kPrime) + uint64_t(r >> 61);
  return s >= kPrime ? s - kPrime : s;
}

EvaluationCache::Key digest(std::string_view bytes) {
  static const std::array<uint64_t, 2> points = [] {
    std::array<uint64_t, 2> p;
    try {
      std::random_device device;
      for (uint64_t& x : p) x = uint64_t(device()) << 32 | device();
    } catch (const std::exception&) {  // no entropy source: the clock's, still per process
      std::seed_seq seed{uint64_t(std::chrono::steady_clock::now().time_since_epoch().count()),
                         uint64_t(std::chrono::system_clock::now().time_since_epoch().count())};
      std::mt19937_64 generator(seed);
      for (uint64_t& x : p) x = generator();
    }
    for (uint64_t& x : p) x = 1 + x % (kPrime - 1);
    return p;
  }();
  uint64_t a = bytes.size(), b = bytes.size();  // the length first: no string is a prefix
  auto add = [&](uint64_t piece) {
    a = times_mod(a, points[0]) + piece, b = times_mod(b, points[1]) + piece;
    a -= a >= kPrime ? kPrime : 0, b -= b >= kPrime ? kPrime : 0;
  };
  size_t i = 0;
  for (; i + 4 <= bytes.size(); i += 4) {
    uint32_t piece;
    std::memcpy(&piece, bytes.data() + i, 4);
    add(piece);
  }
  uint32_t rest = 0;
  std::memcpy(&rest, bytes.data() + i, bytes.size() - i);
  add(rest);
  return {a, b};
}

// The key bytes of a contact evaluation, in a buffer of the calling thread's.
std::string_view pose_key(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s, int level,
                          const PadSampling& sampling) {
  thread_local std::string key;
  key.clear();
  put_pose(key, X_OG);
  put(key, int32_t(s.model)), put(key, int32_t(sampling.coarse_spans));
  put(key, int32_t(sampling.fine_cells)), put(key, int32_t(sampling.name_stress_model));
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

// An evaluation as it is kept, and back: the same numbers. A field added to either
// struct must be kept here too, or a remembered evaluation would lose it: their sizes
// say when one was.
static_assert(sizeof(PadContact) == 120 && sizeof(GraspEvaluation) == 400,
              "PadContact or GraspEvaluation changed: keep the new fields in StoredEvaluation");
EvaluationCache::StoredEvaluation packed(const GraspEvaluation& e) {
  EvaluationCache::StoredEvaluation out{};
  for (int i = 0; i < 3; ++i) out.p_OG[i] = e.X_OG.translation()[i];
  out.width_m = e.width_m, out.stability_index = e.stability_index;
  out.reject = uint8_t(e.reject);
  for (int k = 0; k < 2; ++k) {
    const PadContact& c = e.contacts[k];
    EvaluationCache::StoredContact& o = out.contacts[k];
    o.first_touch_m = c.first_touch_m, o.force_integral_m3 = c.force_integral_m3;
    o.e_n = c.e_n, o.area = c.area, o.cop_y_m = c.cop_y_m, o.cop_z_m = c.cop_z_m;
    for (int i = 0; i < 3; ++i) o.p_OC[i] = c.p_OC[i], o.n_O[i] = c.n_O[i];
    o.regions = c.regions, o.touched = c.touched;
    o.condition = uint8_t(c.condition), o.stress_model = uint8_t(c.stress_model);
  }
  return out;
}

// X_OG: the pose asked for, whose rotation evaluate_grasp() keeps.
GraspEvaluation unpacked(const EvaluationCache::StoredEvaluation& e,
                         const Eigen::Isometry3d& X_OG) {
  GraspEvaluation out;
  out.X_OG = X_OG;
  out.X_OG.translation() = Eigen::Vector3d(e.p_OG[0], e.p_OG[1], e.p_OG[2]);
  out.width_m = e.width_m, out.stability_index = e.stability_index;
  out.reject = RejectReason(e.reject);
  for (int k = 0; k < 2; ++k) {
    const EvaluationCache::StoredContact& c = e.contacts[k];
    PadContact& o = out.contacts[k];
    o.first_touch_m = c.first_touch_m, o.force_integral_m3 = c.force_integral_m3;
    o.e_n = c.e_n, o.area = c.area, o.cop_y_m = c.cop_y_m, o.cop_z_m = c.cop_z_m;
    o.p_OC = Eigen::Vector3d(c.p_OC[0], c.p_OC[1], c.p_OC[2]);
    o.n_O = Eigen::Vector3d(c.n_O[0], c.n_O[1], c.n_O[2]);
    o.regions = c.regions, o.touched = c.touched != 0;
    o.condition = ContactCondition(c.condition), o.stress_model = StressModel(c.stress_model);
  }
  return out;
}

}  // namespace

template <class V>
const V* EvaluationCache::Tables<V>::find(const std::string& outer, const Key& inner) const {
  for (const Table& t : tables_) {
    if (t.key != outer) continue;
    const auto it = t.entries.find(inner);
    return it == t.entries.end() ? nullptr : &it->second;
  }
  return nullptr;
}

template <class V>
void EvaluationCache::Tables<V>::insert(std::string outer, const Key& inner, const V& value) {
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
  // The entry: its key and value, the hash map's node link and bucket, malloc's header.
  const size_t more = sizeof(std::pair<const Key, V>) + 3 * sizeof(void*);
  if (table->bytes + more <= kTableBytes && table->entries.emplace(inner, value).second)
    table->bytes += more, bytes_ += more;
  while (bytes_ > kKindBytes && tables_.size() > 1)  // the front one is the one just used
    bytes_ -= tables_.back().bytes, tables_.pop_back();
}

GraspEvaluation EvaluationCache::evaluate(const Eigen::Isometry3d& X_OG, const GraspSurfaces& s,
                                          int level, const GripperParams& gripper,
                                          const PadSampling& sampling) {
  // One entry for a pose and its half turn: evaluate_grasp() answers the canonical one.
  if (!is_canonical_grasp_pose(X_OG))
    return half_turned(evaluate(half_turned(X_OG), s, level, gripper, sampling));
  std::string outer = pads_key(gripper);
  const Key inner = digest(pose_key(X_OG, s, level, sampling));
  {
    std::lock_guard lock(mutex_);
    if (const StoredEvaluation* e = contacts_.find(outer, inner))
      return with_friction(unpacked(*e, X_OG), gripper);
  }
  const GraspEvaluation e = evaluate_grasp(X_OG, s, gripper, sampling);
  const StoredEvaluation stored = packed(e);
  std::lock_guard lock(mutex_);
  contacts_.insert(std::move(outer), inner, stored);
  return e;
}

bool EvaluationCache::object_collision(const Eigen::Isometry3d& X_OG, double width_m,
                                       const GripperParams& gripper,
                                       const std::function<bool()>& object_collides) {
  std::string outer = gripper_key(gripper);
  thread_local std::string bytes;
  bytes.clear();
  put_pose(bytes, X_OG);
  put(bytes, width_m);
  const Key inner = digest(bytes);
  {
    std::lock_guard lock(mutex_);
    if (const bool* hit = collisions_.find(outer, inner)) return *hit;
  }
  const bool hit = object_collides();
  std::lock_guard lock(mutex_);
  collisions_.insert(std::move(outer), inner, hit);
  return hit;
}

size_t EvaluationCache::bytes() const {
  std::lock_guard lock(mutex_);
  return contacts_.bytes() + collisions_.bytes();
}

}  // namespace quadgrasp
