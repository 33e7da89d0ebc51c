// A grasp's figures besides its index (core/planning/grasp_figures.h, issue 11): the
// robust index over perturbed poses, the grip force against the object's weight, and
// score() giving a plan's figures back; the plan memo keyed by every figure option.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <cmath>
#include <numbers>

#include "core/common/errors.h"
#include "core/mechanics/grip_force.h"
#include "core/planning/grasp_figures.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/segmented_mesh.h"

namespace quadgrasp {
namespace {

const SegmentedMesh& bottle() {
  static const auto b = segment_for_planning(make_pet_bottle());
  return *b;
}

// A side grasp through the bottle's axis at height z: approach −x_O, closing y_O, so
// y_G (the pad width) runs along the axis.
Eigen::Isometry3d side_grasp(double z) {
  return grasp_pose({0, 0, z}, {-1, 0, 0}, {0, 1, 0});
}

ScoreResult score_with(const Eigen::Isometry3d& X_OG, const FigureOptions& figures,
                       const Scene& scene = {}) {
  return score(bottle().context, X_OG, std::nullopt, GripperParams{}, ContactModelKind::quadric,
               scene, figures);
}

ObjectLoad bottle_load(double mass_kg = 0.35) {
  ObjectLoad load;
  load.mass_kg = mass_kg;
  load.p_OOcm = bottle().context.mass.p_OOcm;
  return load;
}

TEST(GraspFigures, TheBottleWaistLosesItsIndexFiveMillimetresOffWhileTheBodyKeepsIt) {
  // DESIGN §1.4: the waist scores 0.0100 with both pads on it, 0.0039 five millimetres
  // along the axis (one edge patch); the cylindrical body keeps 0.0076 along it.
  FigureOptions figures;
  figures.pose_tolerance = PoseTolerance{0.005, 0.05};
  const ScoreResult waist = score_with(side_grasp(pet_bottle_waist().z_m), figures);
  ASSERT_EQ(waist.reject, RejectReason::none);
  ASSERT_TRUE(waist.grasp.robust_index);
  EXPECT_NEAR(waist.grasp.stability_index, 0.0100, 0.0003);
  EXPECT_LE(*waist.grasp.robust_index, waist.grasp.stability_index);
  EXPECT_NEAR(*waist.grasp.robust_index, 0.0038, 0.0004);
  const ScoreResult body = score_with(side_grasp(0.035), figures);
  ASSERT_EQ(body.reject, RejectReason::none);
  EXPECT_NEAR(body.grasp.stability_index, 0.0076, 0.0002);
  EXPECT_LE(*body.grasp.robust_index, body.grasp.stability_index);
  EXPECT_GE(*body.grasp.robust_index, 0.95 * body.grasp.stability_index);
  EXPECT_GT(*body.grasp.robust_index, *waist.grasp.robust_index);
  // No tolerance, no robust figures; a zero tolerance gives the nominal back (to the
  // perturbed poses' coarser sampling, 1 %).
  EXPECT_FALSE(score_with(side_grasp(0.035), FigureOptions{std::nullopt, std::nullopt})
                   .grasp.robust_index.has_value());
  figures.pose_tolerance = PoseTolerance{0, 0};
  const ScoreResult zero = score_with(side_grasp(0.035), figures);
  EXPECT_NEAR(*zero.grasp.robust_index, zero.grasp.stability_index,
              0.01 * zero.grasp.stability_index);
}

TEST(GraspFigures, ThePerturbedPosesAreTheDocumentedEight) {
  const Eigen::Isometry3d X_OG = side_grasp(0.085);
  const auto X = perturbed_poses(X_OG, PoseTolerance{0.002, 0.05});
  const Eigen::Vector3d y = X_OG.linear().col(1), z = X_OG.linear().col(2);
  const Eigen::Vector3d shifts[4] = {0.002 * y, -0.002 * y, 0.002 * z, -0.002 * z};
  for (int i = 0; i < 4; ++i) {
    EXPECT_TRUE(X[i].linear().isApprox(X_OG.linear())) << i;
    EXPECT_TRUE((X[i].translation() - X_OG.translation()).isApprox(shifts[i])) << i;
  }
  for (int i = 4; i < 8; ++i) {
    EXPECT_TRUE(X[i].translation().isApprox(X_OG.translation())) << i;
    const Eigen::AngleAxisd turn(X_OG.linear().transpose() * X[i].linear());
    EXPECT_NEAR(turn.angle(), 0.05, 1e-12) << i;
    const Eigen::Vector3d axis = i < 6 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
    EXPECT_NEAR(std::abs(turn.axis().dot(axis)), 1, 1e-12) << i;
  }
}

TEST(GraspFigures, AHorizontalGraspThroughAnUprightBottlesAxisNeedsMgOverTwoMu) {
  // Gravity along the pads' tangent planes, through the closing axis: each pad carries
  // half the weight by friction, μN = mg/2.
  const double m = 0.35, g = 9.81, mu = GripperParams{}.friction;
  FigureOptions figures;
  figures.load = bottle_load(m);
  for (double z : {pet_bottle_waist().z_m, 0.035}) {
    const ScoreResult r = score_with(side_grasp(z), figures);
    ASSERT_EQ(r.reject, RejectReason::none);
    ASSERT_TRUE(r.grasp.required_grip_force_N);
    EXPECT_NEAR(*r.grasp.required_grip_force_N, m * g / (2 * mu), 0.01 * m * g / (2 * mu)) << z;
    ASSERT_TRUE(r.grasp.robust_required_grip_force_N);
    EXPECT_GE(*r.grasp.robust_required_grip_force_N, *r.grasp.required_grip_force_N) << z;
  }
  // Every side grasp of a plan whose closing axis is horizontal through the axis.
  PlanOptions options;
  options.max_grasps = 20;
  options.figures = figures;
  int through_the_axis = 0;
  for (const Grasp& grasp : plan_uncached(bottle().context, options).grasps) {
    const Eigen::Vector3d x = grasp.X_OG.linear().col(0), p = grasp.X_OG.translation();
    if (std::abs(x.z()) > 1e-3 || p.head<2>().norm() > 1e-4) continue;
    ++through_the_axis;
    EXPECT_NEAR(*grasp.required_grip_force_N, m * g / (2 * mu), 0.01 * m * g / (2 * mu))
        << "rank " << grasp.rank;
  }
  EXPECT_GT(through_the_axis, 0);
}

TEST(GraspFigures, TheWeightIsTurnedIntoTheObjectFrameByTheObjectPose) {
  // The bottle lying with its axis along −x_W... R_WO's third row is (−1, 0, 0): the
  // weight m·g·R_WOᵀ(0, 0, −1) = (m·g, 0, 0) in O, along the bottle's x_O.
  Scene scene;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = (Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitZ()) *
                   Eigen::AngleAxisd(std::numbers::pi / 2, Eigen::Vector3d::UnitY()))
                      .toRotationMatrix();
  ASSERT_TRUE(X_WO.linear().row(2).isApprox(Eigen::RowVector3d(-1, 0, 0)));
  scene.X_WO = X_WO;
  FigureOptions figures;
  figures.load = bottle_load();
  const ScoreResult r = score_with(side_grasp(pet_bottle_waist().z_m), figures, scene);
  ASSERT_EQ(r.reject, RejectReason::none);
  GripLoad load;
  load.force_O = Eigen::Vector3d(0.35 * 9.81, 0, 0);
  load.p_OOcm = figures.load->p_OOcm;
  const auto soft = [](const PadContact& c) { return SoftContact{c.p_OC, -c.n_O, c.e_n}; };
  const double expected = required_grip_force(soft(r.grasp.contacts[0]), soft(r.grasp.contacts[1]),
                                              GripperParams{}.friction, load);
  EXPECT_NEAR(*r.grasp.required_grip_force_N, expected, 1e-9 * expected);
}

// Scoring a pose re-centres it again; where the mesh's first touch is not exactly
// invariant to that (on the snowman's sphere the refined first touch alternates by
// 1 µm between two lattice nodes at equal distance) the figures move by a few 1e-4 (the
// area by 1e-3); everywhere else they agree to rounding.
void expect_close(double a, double b, const std::string& what) {
  EXPECT_NEAR(a, b, 2e-3 * std::max(std::abs(a), std::abs(b)) + 1e-12) << what;
}

TEST(GraspFigures, ScoringAPlansGraspsGivesTheirFiguresBack) {
  for (const char* name : {"pet_bottle", "snowman", "tokkuri"}) {
    Mesh mesh;
    for (auto& [n, m] : example_meshes())
      if (n == name) mesh = m;
    const auto p = segment_for_planning(mesh);
    PlanOptions options;
    options.figures.load = ObjectLoad{0.3, p->context.mass.p_OOcm, {0, 0, -9.81}};
    const PlanResult r = plan_uncached(p->context, options);
    ASSERT_FALSE(r.grasps.empty()) << name;
    for (const Grasp& g : r.grasps) {
      const std::string what = std::string(name) + " rank " + std::to_string(g.rank);
      const ScoreResult s = score(p->context, g.X_OG, g.source, options.gripper,
                                  ContactModelKind::quadric, options.scene, options.figures);
      ASSERT_EQ(s.reject, RejectReason::none) << what;
      expect_close(s.grasp.stability_index, g.stability_index, what + " index");
      expect_close(s.grasp.epsilon, g.epsilon, what + " epsilon");
      expect_close(s.grasp.width_m, g.width_m, what + " width");
      for (int i = 0; i < 2; ++i) {
        expect_close(s.grasp.contacts[i].e_n, g.contacts[i].e_n, what + " e_n");
        expect_close(s.grasp.contacts[i].area, g.contacts[i].area, what + " area");
      }
      expect_close(*s.grasp.robust_index, *g.robust_index, what + " robust index");
      expect_close(*s.grasp.required_grip_force_N, *g.required_grip_force_N, what + " force");
      expect_close(*s.grasp.robust_required_grip_force_N, *g.robust_required_grip_force_N,
                   what + " robust force");
    }
  }
}

TEST(GraspFigures, EveryFigureOptionIsPartOfThePlanMemosKey) {
  // Planned once with each option changed, the memo must miss: with the context's
  // segmentation swapped for an empty one a miss answers no grasp, a hit the old ones.
  const SegmentedMesh& b = bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  PlanOptions options;
  options.figures.load = bottle_load();
  ASSERT_FALSE(plan(context, options).grasps.empty());
  const Segmentation nothing;
  PlanningContext emptied = context;
  emptied.segmentation = &nothing;
  ASSERT_FALSE(plan(emptied, options).grasps.empty()) << "not answered from the memo";
  std::vector<std::pair<std::string, PlanOptions>> changed;
  auto with = [&](const std::string& what, auto change) {
    PlanOptions o = options;
    change(o);
    changed.push_back({what, o});
  };
  with("no load", [](PlanOptions& o) { o.figures.load.reset(); });
  with("mass", [](PlanOptions& o) { o.figures.load->mass_kg += 0.01; });
  with("centre of mass", [](PlanOptions& o) { o.figures.load->p_OOcm.z() += 0.001; });
  with("gravity", [](PlanOptions& o) { o.figures.load->gravity_W.x() = 0.1; });
  with("no tolerance", [](PlanOptions& o) { o.figures.pose_tolerance.reset(); });
  with("tolerance position", [](PlanOptions& o) { o.figures.pose_tolerance->position_m = 0.003; });
  with("tolerance angle", [](PlanOptions& o) { o.figures.pose_tolerance->angle_rad = 0.06; });
  with("rank_by", [](PlanOptions& o) { o.rank_by = RankBy::epsilon; });
  with("separation position", [](PlanOptions& o) { o.min_separation.position_m = 0.004; });
  with("separation angle", [](PlanOptions& o) { o.min_separation.angle_rad = 0.2; });
  for (const auto& [what, o] : changed)
    EXPECT_TRUE(plan(emptied, o).grasps.empty()) << what << " was answered from the memo";
}

TEST(GraspFigures, RankingByAKeyWithoutItsFiguresIsAnInputError) {
  PlanOptions options;
  options.rank_by = RankBy::required_grip_force;  // no load
  EXPECT_THROW(plan(bottle().context, options), InputError);
  options.rank_by = RankBy::robust_index;
  options.figures.pose_tolerance.reset();
  EXPECT_THROW(plan(bottle().context, options), InputError);
  options.rank_by = RankBy::stability_index;
  options.min_separation.position_m = -1;
  EXPECT_THROW(plan(bottle().context, options), InputError);
}

}  // namespace
}  // namespace quadgrasp
