#include "core/planning/ranking.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "core/common/errors.h"
#include "core/planning/grasp_figures.h"

namespace quadgrasp {

double grasp_angle_rad(const Eigen::Isometry3d& X_OA, const Eigen::Isometry3d& X_OB) {
  const Eigen::Matrix3d R_AB = X_OA.linear().transpose() * X_OB.linear();
  // The angle of a rotation R is acos((tr R − 1)/2); B turned a half turn about its z_G
  // is R_AB · diag(−1, −1, 1), whose trace is −R₀₀ − R₁₁ + R₂₂.
  const double trace = std::max(R_AB.trace(), -R_AB(0, 0) - R_AB(1, 1) + R_AB(2, 2));
  return std::acos(std::clamp((trace - 1) / 2, -1.0, 1.0));
}

bool too_close(const Eigen::Isometry3d& X_OA, const Eigen::Isometry3d& X_OB,
               const MinSeparation& separation) {
  return (X_OA.translation() - X_OB.translation()).norm() < separation.position_m &&
         grasp_angle_rad(X_OA, X_OB) < separation.angle_rad;
}

void validate_ranking(const PlanOptions& options) {
  auto fail = [](const std::string& message) {
    throw InputError(InputErrorKind::invalid_argument, message);
  };
  const FigureOptions& f = options.figures;
  if (options.rank_by == RankBy::required_grip_force && !f.load)
    fail("rank_by required_grip_force needs the object's mass (object)");
  if (options.rank_by == RankBy::robust_index && !f.pose_tolerance)
    fail("rank_by robust_index needs a pose_tolerance");
  auto non_negative = [](double v) { return std::isfinite(v) && v >= 0; };
  if (f.pose_tolerance &&
      !(non_negative(f.pose_tolerance->position_m) && non_negative(f.pose_tolerance->angle_rad)))
    fail("pose_tolerance: position and angle must be finite and not negative");
  if (!(non_negative(options.min_separation.position_m) &&
        non_negative(options.min_separation.angle_rad)))
    fail("min_separation: position and angle must be finite and not negative");
  if (f.load && !(non_negative(f.load->mass_kg) && f.load->p_OOcm.allFinite() &&
                  f.load->gravity_W.allFinite()))
    fail("object: the mass must be finite and not negative, the centre of mass and gravity finite");
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct Figures {
  const PlanningContext& c;
  const PlanOptions& options;
  std::vector<RankEntry>& entries;
  ThreadPool* pool;
  EvaluationCache* cache;

  void epsilon(const std::vector<size_t>& which) const {
    parallel_for(pool, which.size(), [&](size_t k) {
      RankEntry& r = entries[which[k]];
      if (r.has_epsilon) return;
      r.grasp.epsilon = epsilon_of(c, r.grasp, options.gripper);
      r.has_epsilon = true;
    });
  }
  void required_force(const std::vector<size_t>& which) const {
    const auto& load = options.figures.load;
    if (!load) return;
    parallel_for(pool, which.size(), [&](size_t k) {
      Grasp& g = entries[which[k]].grasp;
      if (!g.required_grip_force_N)
        g.required_grip_force_N = required_grip_force_of(
            g.contacts, *load, options.scene.object_pose(), options.gripper.friction);
    });
  }
  void robust(const std::vector<size_t>& which) const {
    required_force(which);  // the nominal force first: the robust one is the worst of all
    std::vector<Grasp*> missing;
    for (size_t i : which)
      if (!entries[i].has_robust)
        missing.push_back(&entries[i].grasp), entries[i].has_robust = true;
    add_robust_figures(c, missing, options.gripper, options.figures, options.scene.object_pose(),
                       pool, cache);
  }
};

// The key rank_by orders by, greater first (a force ascending: its negative; a NaN last).
double key_of(const RankEntry& r, RankBy rank_by) {
  double key = r.grasp.stability_index;
  if (rank_by == RankBy::epsilon) key = r.grasp.epsilon;
  if (rank_by == RankBy::required_grip_force) key = -r.grasp.required_grip_force_N.value_or(kInf);
  if (rank_by == RankBy::robust_index) key = r.grasp.robust_index.value_or(0);
  return std::isnan(key) ? -kInf : key;
}

// The entries in rank order, one at a time. For robust_index the robust figures are
// computed only as far as needed: robust_index ≤ stability_index, so down the ranking by
// index, once the best robust index found beats the index of every grasp not yet
// evaluated, it is the next in robust order (exactly the order of them all).
class RankCursor {
 public:
  RankCursor(const Figures& figures, RankBy rank_by)
      : figures_(figures),
        entries_(figures.entries),
        rank_by_(rank_by),
        lazy_(rank_by == RankBy::robust_index),
        pending_(Before{this, rank_by}) {
    order_.resize(entries_.size());
    for (size_t i = 0; i < order_.size(); ++i) order_[i] = i;
    std::sort(order_.begin(), order_.end(),
              Before{this, lazy_ ? RankBy::stability_index : rank_by});
  }
  bool done() const { return next_ == order_.size() && pending_.empty(); }
  // The next entry in rank order; lookahead: how many to evaluate at once when lazy.
  size_t next(size_t lookahead) {
    if (!lazy_) return order_[next_++];
    while (next_ < order_.size() &&
           (pending_.empty() || !(key_of(entries_[*pending_.begin()], rank_by_) >
                                  entries_[order_[next_]].grasp.stability_index))) {
      const size_t end = std::min(order_.size(), next_ + std::max<size_t>(1, lookahead));
      const std::vector<size_t> batch(order_.begin() + long(next_), order_.begin() + long(end));
      figures_.robust(batch);
      pending_.insert(batch.begin(), batch.end());
      next_ = end;
    }
    const size_t best = *pending_.begin();
    pending_.erase(pending_.begin());
    return best;
  }

 private:
  struct Before {
    const RankCursor* cursor;
    RankBy rank_by;
    bool operator()(size_t a, size_t b) const {
      const RankEntry &ra = cursor->entries_[a], &rb = cursor->entries_[b];
      const double ka = key_of(ra, rank_by), kb = key_of(rb, rank_by);
      return ka > kb || (ka == kb && ra.candidate < rb.candidate);
    }
  };
  const Figures& figures_;
  std::vector<RankEntry>& entries_;
  RankBy rank_by_;
  bool lazy_;
  std::vector<size_t> order_;
  size_t next_ = 0;
  std::set<size_t, Before> pending_;  // lazy: evaluated, not yet returned
};

}  // namespace

std::vector<size_t> rank_and_keep(const PlanningContext& c, const PlanOptions& options,
                                  std::vector<RankEntry>& entries, ThreadPool* pool,
                                  PlanStats& stats, EvaluationCache* cache) {
  validate_ranking(options);
  const RankBy rank_by = options.rank_by;
  const Figures figures{c, options, entries, pool, cache};
  std::vector<size_t> all(entries.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = i;
  if (rank_by == RankBy::required_grip_force) figures.required_force(all);
  if (rank_by == RankBy::epsilon) figures.epsilon(all);
  RankCursor cursor(figures, rank_by);

  std::vector<size_t> kept;
  auto close_to_kept = [&](size_t i) {
    return std::any_of(kept.begin(), kept.end(), [&](size_t k) {
      return too_close(entries[k].grasp.X_OG, entries[i].grasp.X_OG, options.min_separation);
    });
  };
  // In batches of as many as are still missing (epsilon in parallel), each batch then
  // judged in order: the same answer as one grasp at a time.
  while (kept.size() < options.max_grasps && !cursor.done()) {
    const size_t missing = options.max_grasps - kept.size();
    std::vector<size_t> batch;
    while (batch.size() < missing && !cursor.done()) {
      const size_t i = cursor.next(missing - batch.size());
      if (close_to_kept(i))
        ++stats.duplicates;
      else
        batch.push_back(i);
    }
    figures.epsilon(batch);
    for (size_t i : batch) {
      if (close_to_kept(i)) {
        ++stats.duplicates;
        continue;
      }
      if (!(entries[i].grasp.epsilon > 0)) {
        ++stats.rejected[RejectReason::not_force_closure];
        if (!options.allow_non_force_closure) continue;
      }
      kept.push_back(i);
    }
    options.deadline.check();
  }
  return kept;
}

}  // namespace quadgrasp
