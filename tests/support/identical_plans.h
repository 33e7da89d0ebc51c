// Two plan answers compared number for number, bit for bit (gtest expectations naming
// `what` and the rank): grasps, poses, widths, every figure, sources, both pads'
// contacts, and the counts of duplicates and rejections.
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "core/planning/planner.h"

namespace quadgrasp::testing {

inline void expect_identical_plans(const PlanResult& a, const PlanResult& b,
                                   const std::string& what) {
  ASSERT_EQ(a.grasps.size(), b.grasps.size()) << what;
  EXPECT_EQ(a.stats.duplicates, b.stats.duplicates) << what;
  EXPECT_EQ(a.stats.rejected, b.stats.rejected) << what;
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    const Grasp &x = a.grasps[i], &y = b.grasps[i];
    const std::string at = what + " rank " + std::to_string(i);
    EXPECT_EQ(x.X_OG.matrix(), y.X_OG.matrix()) << at;
    EXPECT_EQ(x.width_m, y.width_m) << at;
    EXPECT_EQ(x.stability_index, y.stability_index) << at;
    EXPECT_EQ(x.epsilon, y.epsilon) << at;
    EXPECT_EQ(x.robust_index, y.robust_index) << at;
    EXPECT_EQ(x.required_grip_force_N, y.required_grip_force_N) << at;
    EXPECT_EQ(x.robust_required_grip_force_N, y.robust_required_grip_force_N) << at;
    ASSERT_EQ(x.source.has_value(), y.source.has_value()) << at;
    if (x.source) {
      EXPECT_EQ(x.source->type, y.source->type) << at;
      EXPECT_EQ(x.source->clusters, y.source->clusters) << at;
    }
    for (int k = 0; k < 2; ++k) {
      const PadContact &c = x.contacts[k], &d = y.contacts[k];
      EXPECT_EQ(c.e_n, d.e_n) << at;
      EXPECT_EQ(c.area, d.area) << at;
      EXPECT_EQ(c.force_integral_m3, d.force_integral_m3) << at;
      EXPECT_EQ(c.p_OC, d.p_OC) << at;
      EXPECT_EQ(c.n_O, d.n_O) << at;
      EXPECT_EQ(c.regions, d.regions) << at;
    }
  }
}

}  // namespace quadgrasp::testing
