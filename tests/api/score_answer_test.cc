// The score answer's contract (DESIGN §3, api/openapi.json ScoreAnswer): a pose that
// holds has every figure; a rejected one has its pose and null figures, never
// placeholders (a width of 0, contacts at the origin with a zero normal, an index).
#include <gtest/gtest.h>

#include "api/plan_answer.h"

#include <limits>

namespace quadgrasp {
namespace {

ScoreResult scored(RejectReason reject) {
  ScoreResult r;
  r.reject = reject;
  r.grasp.X_OG.translation() = Eigen::Vector3d(0.01, 0.02, 0.03);
  r.grasp.width_m = 0.05;
  for (PadContact& c : r.grasp.contacts) {
    c.touched = true;
    c.e_n = 0.004;
    c.area = 1e-4;
    c.n_O = Eigen::Vector3d::UnitX();
  }
  r.grasp.stability_index = 0.004;
  r.grasp.epsilon = 0.02;
  return r;
}

api::Json answer_of(const ScoreResult& r) {
  return api::score_answer("id", false, GripperParams{}, r, std::nullopt, api::Json::object(), {});
}

TEST(ScoreAnswer, RejectedPoseHasNullFiguresAndKeepsItsPose) {
  for (RejectReason reason :
       {RejectReason::width, RejectReason::no_contact, RejectReason::off_target,
        RejectReason::collision, RejectReason::obstacle, RejectReason::degenerate_contact}) {
    const api::Json a = answer_of(scored(reason));
    const std::string what(to_string(reason));
    EXPECT_EQ(a["rejected"], what);
    const api::Json& g = a["grasp"];
    for (const char* key : {"width", "contacts", "stability_index", "epsilon"}) {
      ASSERT_TRUE(g.contains(key)) << what << " " << key;
      EXPECT_TRUE(g[key].is_null()) << what << " " << key << ": " << g[key];
    }
    EXPECT_EQ(g["pose"]["position"], api::Json::array({0.01, 0.02, 0.03})) << what;
    EXPECT_TRUE(g["approach"].is_array()) << what;
    EXPECT_TRUE(g["closing"].is_array()) << what;
  }
}

TEST(ScoreAnswer, HeldPoseHasEveryFigure) {
  const api::Json a = answer_of(scored(RejectReason::none));
  EXPECT_TRUE(a["rejected"].is_null());
  const api::Json& g = a["grasp"];
  EXPECT_EQ(g["width"], 0.05);
  EXPECT_EQ(g["stability_index"], 0.004);
  EXPECT_EQ(g["epsilon"], 0.02);
  ASSERT_EQ(g["contacts"].size(), 2u);
  EXPECT_EQ(g["contacts"][0]["e_n"], 0.004);
}

// issue 11: a rejected pose has no grip force or robust figure, even if one was set; a
// held one that no force holds says holds false and carries no infinity.
TEST(ScoreAnswer, RejectedPoseHasNoGripForceFiguresAndNoForceIsNoNumber) {
  GripperParams gripper;
  gripper.max_grip_force = 20;
  ScoreResult rejected = scored(RejectReason::no_contact);
  rejected.grasp.required_grip_force_N = 5;
  rejected.grasp.robust_index = 0.003;
  const api::Json r =
      api::score_answer("id", false, gripper, rejected, std::nullopt, api::Json::object(), {});
  for (const char* key : {"robust_index", "required_grip_force", "robust_required_grip_force",
                          "holds", "grip_force_margin"})
    EXPECT_FALSE(r["grasp"].contains(key)) << key;

  ScoreResult never = scored(RejectReason::none);
  never.grasp.required_grip_force_N = std::numeric_limits<double>::infinity();
  const api::Json n =
      api::score_answer("id", false, gripper, never, std::nullopt, api::Json::object(), {});
  EXPECT_FALSE(n["grasp"].contains("required_grip_force"));
  EXPECT_EQ(n["grasp"]["holds"], false);
  EXPECT_FALSE(n["grasp"].contains("grip_force_margin"));
  EXPECT_EQ(n["gripper"]["max_grip_force"], 20.0);
  EXPECT_EQ(n.dump().find("inf"), std::string::npos);
}

}  // namespace
}  // namespace quadgrasp
