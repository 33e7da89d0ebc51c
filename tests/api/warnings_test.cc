// api/warnings.h: each warning on a constructed case with a known answer, and a real
// plan on generated meshes that come back empty for a reason the warning names.
#include "api/warnings.h"

#include <gtest/gtest.h>

#include "core/planning/planner.h"
#include "core/segmentation/segmentation.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp::api {
namespace {

MeshInfo info_of(const Mesh& mesh, std::string unit = "m") {
  MeshInfo info;
  info.unit = std::move(unit);
  info.bbox_min = info.bbox_max = mesh.vertices.at(0);
  for (const auto& v : mesh.vertices) {
    info.bbox_min = info.bbox_min.cwiseMin(v);
    info.bbox_max = info.bbox_max.cwiseMax(v);
  }
  return info;
}

bool has(const std::vector<std::string>& warnings, const std::string& text) {
  for (const auto& w : warnings)
    if (w.find(text) != std::string::npos) return true;
  return false;
}

std::string all(const std::vector<std::string>& warnings) {
  std::string out;
  for (const auto& w : warnings) out += "[" + w + "] ";
  return out;
}

TEST(Warnings, NoneForAHandSizedMeshWithoutAScene) {
  const Mesh box = make_box({0.06, 0.04, 0.1}, 0.3);
  const MeshInfo info = info_of(box);
  EXPECT_TRUE(answer_warnings({.info = &info}).empty());
}

TEST(Warnings, EveryCandidateRejectedNamesTheReasonsByDecreasingCount) {
  const MeshInfo info = info_of(make_box({0.06, 0.04, 0.1}, 0.3));
  const GripperParams gripper;
  PlanResult result;
  result.stats.candidates = 100;
  result.stats.duplicates = 4;
  result.stats.rejected = {{RejectReason::width, 60},
                           {RejectReason::no_contact, 0},
                           {RejectReason::off_target, 30},
                           {RejectReason::collision, 0},
                           {RejectReason::obstacle, 6}};
  const auto w = answer_warnings({.info = &info, .gripper = &gripper, .plan = &result});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0].rfind("no grasp: 96 candidates rejected (width 60, off_target 30, obstacle 6); "
                       "the object is 60 × 40 × "
                       "100 mm (bounding box), the stroke [0 mm, 85 mm]",
                       0),
            0u)
      << w[0];
  // With a grasp there is nothing to explain.
  result.grasps.emplace_back();
  EXPECT_TRUE(answer_warnings({.info = &info, .gripper = &gripper, .plan = &result}).empty());
}

// A 2 mm plate: the pads close on it, but each pressed closing_depth (2 mm) deep they
// would pass each other. The hint says so, and what to change.
TEST(Warnings, WidthRejectionsOnAThinPartSayWhatThePadsWouldPressPast) {
  const MeshInfo info = info_of(make_box({0.1, 0.06, 0.002}, 0.3));
  const GripperParams gripper;
  PlanResult result;
  result.stats.candidates = 4;
  result.stats.rejected = {{RejectReason::width, 4}};
  result.stats.too_thin = 4;
  result.stats.thinnest_m = 0.002;
  const auto w = answer_warnings({.info = &info, .gripper = &gripper, .plan = &result});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0],
            "no grasp: 4 candidates rejected (width 4); the object is 100 × 60 × 2 mm (bounding "
            "box), the stroke [0 mm, 85 mm]; 4 closed on a part as thin as 2 mm, under "
            "min_opening + 2 × closing_depth (4 mm): each pad presses closing_depth deep; a "
            "smaller closing_depth pinches thinner parts");
}

// A 102 mm can: its candidates (rims, lids) fail for other reasons, and the hint says
// too that no side of it fits the stroke.
TEST(Warnings, RejectedCandidatesOnAnObjectWiderThanTheStrokeSaySo) {
  const MeshInfo info = info_of(make_cylinder(0.051, 0.14, 0.3));
  const GripperParams gripper;
  PlanResult result;
  result.stats.candidates = 16;
  result.stats.rejected = {{RejectReason::no_contact, 8}, {RejectReason::collision, 8}};
  const auto w = answer_warnings({.info = &info, .gripper = &gripper, .plan = &result});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0],
            "no grasp: 16 candidates rejected (no_contact 8, collision 8); the object is 102 × "
            "102 × 140 mm (bounding box), wider than max_opening 85 mm along every side");
}

TEST(Warnings, NoCandidateSaysTheObjectIsWiderThanTheStroke) {
  const MeshInfo info = info_of(make_box({0.2, 0.15, 0.3}, 0.3));
  const GripperParams gripper;
  const PlanResult empty;
  const auto w = answer_warnings({.info = &info, .gripper = &gripper, .plan = &empty});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0],
            "no grasp: no candidate: the object is 200 × 150 × 300 mm (bounding box), wider than "
            "max_opening 85 mm "
            "along every side");
}

TEST(Warnings, NoCandidateSaysNoClusterIsLargeEnough) {
  const MeshInfo info = info_of(make_box({0.04, 0.04, 0.04}, 0.3));
  Segmentation segmentation;
  segmentation.levels.resize(1);
  Cluster small;
  small.faces = {0, 1};
  small.area_m2 = 0.00016;  // a 40 × 4 mm strip: enough area, too narrow
  small.form.extent_min = {-0.02, -0.002, 0};
  small.form.extent_max = {0.02, 0.002, 0};
  segmentation.levels[0].clusters = {small, small};
  const GripperParams gripper;
  const PlanResult empty;
  const auto w = answer_warnings(
      {.info = &info, .gripper = &gripper, .segmentation = &segmentation, .plan = &empty});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0],
            "no grasp: no candidate: no cluster is large enough to carry a pad (the largest has 2 "
            "faces, 1.6 cm² and is 4 mm across; a pad of 22 mm × 38 mm needs 1.21 cm² "
            "(pad_width²/4) and 5.5 mm across (pad_width/4))");
}

// Clusters large enough for a pad whose shapes give no candidate (a flaring hyperboloid
// with its waist outside, a paraboloid's "other"): the hint says so, not that every
// cluster is too small.
TEST(Warnings, NoCandidateFromLargeClustersSaysTheirShapesGiveNone) {
  const MeshInfo info = info_of(make_box({0.04, 0.04, 0.04}, 0.3));
  Segmentation segmentation;
  segmentation.levels.resize(2);
  Cluster large;
  large.faces = {0, 1, 2};
  large.area_m2 = 0.004;
  large.form.extent_min = {-0.03, -0.03, 0.01};
  large.form.extent_max = {0.03, 0.03, 0.05};
  large.form.type = QuadricType::one_sheet_hyperboloid;
  Cluster other = large;
  other.form.type = QuadricType::other;
  segmentation.levels[0].clusters = {large, other};
  segmentation.levels[1].clusters = {other};
  const GripperParams gripper;
  const PlanResult empty;
  const auto w = answer_warnings(
      {.info = &info, .gripper = &gripper, .segmentation = &segmentation, .plan = &empty});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(
      w[0],
      "no grasp: no candidate: the clusters large enough to carry a pad (one_sheet_hyperboloid "
      "1, other 2, over all levels) have no shape a grasp is planned on (an ellipsoid, a "
      "cylinder, a hyperboloid with its waist inside, a taper, a constriction between two "
      "quadrics), and no two planes face each other within max_opening 85 mm");
}

TEST(Warnings, ARejectedScorePoseSaysWhy) {
  const MeshInfo info = info_of(make_box({0.06, 0.04, 0.1}, 0.3));
  const GripperParams gripper;
  ScoreResult score;
  score.reject = RejectReason::width;
  const auto w = answer_warnings({.info = &info, .gripper = &gripper, .score = &score});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0],
            "no grasp: this pose is rejected (width: what lies between the pads is outside the "
            "stroke [0 mm, 85 mm])");
  score.grasp.width_m = 0.002;  // the pads closed, on a part too thin for their depth
  const auto thin = answer_warnings({.info = &info, .gripper = &gripper, .score = &score});
  ASSERT_EQ(thin.size(), 1u) << all(thin);
  EXPECT_EQ(thin[0],
            "no grasp: this pose is rejected (width: the pads close on a part 2 mm thin, under "
            "min_opening + 2 × closing_depth (4 mm): each pad presses closing_depth deep)");
  score.reject = RejectReason::none;
  EXPECT_TRUE(answer_warnings({.info = &info, .gripper = &gripper, .score = &score}).empty());
}

TEST(Warnings, AnElevenMetreObjectReadInMetresAsksAboutTheUnit) {
  const MeshInfo info = info_of(make_dumbbell(2.0, 3.5, 0.8, 0.3));  // 11 m long
  const auto w = answer_warnings({.info = &info});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0],
            "the object is 11 m across (the largest side of its bounding box), over 2 m: is the "
            "unit right? it was "
            "read in m; with unit cm it would be 110 mm");
}

TEST(Warnings, AThreeMillimetreObjectAsksAboutTheUnitItWasReadIn) {
  const MeshInfo info = info_of(make_sphere(0.0015, 0.3), "mm");  // 3 mm across, read in mm
  const auto w = answer_warnings({.info = &info});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_NE(w[0].find("the object is 3 mm across (the largest side of its bounding box), under 5 "
                      "mm: is the unit "
                      "right? it was read in mm; with unit in it would be 76.2 mm"),
            std::string::npos)
      << w[0];
  // The request's unit, when given, is the one named.
  const auto as_cm = answer_warnings({.info = &info, .unit = "cm"});
  ASSERT_EQ(as_cm.size(), 1u);
  EXPECT_NE(as_cm[0].find("it was read in cm"), std::string::npos) << as_cm[0];
}

TEST(Warnings, AnObjectPushedThroughTheTableSaysHowDeep) {
  const Mesh box = make_box({0.06, 0.04, 0.1}, 0.3);  // z in [-0.05, 0.05] in O
  const MeshInfo info = info_of(box);
  Scene scene;
  scene.X_WO = Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0.02));  // bottom at z_W = -0.03
  scene.obstacles.push_back(ObstacleBox{});
  scene.obstacles.push_back(ObstaclePlane{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  const auto w = answer_warnings({.info = &info, .mesh = &box, .scene = &scene});
  ASSERT_EQ(w.size(), 1u) << all(w);
  EXPECT_EQ(w[0].rfind("the object lies up to 30 mm below obstacles[1] (a plane): ", 0), 0u)
      << w[0];
  EXPECT_NE(w[0].find("is object_pose right?"), std::string::npos) << w[0];
  // Resting on the table (to round-off) is no warning; neither is a table under it.
  scene.X_WO = Eigen::Isometry3d(Eigen::Translation3d(0.3, 0, 0.05 - 1e-12));
  EXPECT_TRUE(answer_warnings({.info = &info, .mesh = &box, .scene = &scene}).empty());
  // Without an object pose the plane is in the object frame.
  scene.X_WO.reset();
  const auto through = answer_warnings({.info = &info, .mesh = &box, .scene = &scene});
  ASSERT_EQ(through.size(), 1u);
  EXPECT_EQ(through[0].rfind("the object lies up to 50 mm below obstacles[1] (a plane)", 0), 0u)
      << through[0];
}

TEST(Warnings, ReorientedFacesAreCounted) {
  MeshInfo info = info_of(make_box({0.06, 0.04, 0.1}, 0.3));
  info.faces_reoriented = 12;
  EXPECT_EQ(answer_warnings({.info = &info}),
            std::vector<std::string>{"12 faces were reoriented to face outward"});
  info.faces_reoriented = 1;
  EXPECT_EQ(answer_warnings({.info = &info}),
            std::vector<std::string>{"1 face was reoriented to face outward"});
}

// A load weighed at the volume centroid of a mesh of several pieces (two objects in one
// file) says so; one given its centre of mass, or a mesh of one piece, does not.
TEST(Warnings, ALoadOnAMeshOfSeveralPartsSaysItsCentreOfMassIsTheirs) {
  const MeshInfo info = info_of(make_box({0.06, 0.04, 0.1}, 0.3));
  Figures figures;
  figures.object = ResolvedObject{};
  figures.object->parts = 2;
  EXPECT_EQ(answer_warnings({.info = &info, .figures = &figures}),
            std::vector<std::string>{
                "the mesh is 2 separate parts: the centre of mass is the volume centroid of them "
                "all, as of one rigid object; give object.center_of_mass if the part grasped is "
                "lifted alone"});
  figures.object->center_of_mass_given = true;
  EXPECT_TRUE(answer_warnings({.info = &info, .figures = &figures}).empty());
  figures.object->center_of_mass_given = false;
  figures.object->parts = 1;
  EXPECT_TRUE(answer_warnings({.info = &info, .figures = &figures}).empty());
  figures.object.reset();  // no load: no centre of mass to speak of
  EXPECT_TRUE(answer_warnings({.info = &info, .figures = &figures}).empty());
}

// The real pipeline: a 2.3 m bottle (the shipped one scaled) has no grasp for an 85 mm
// gripper, and its answer names both the cause and the unit.
TEST(Warnings, ARealEmptyPlanOnATwoPointThreeMetreBottleNamesItsCause) {
  const Mesh unit_bottle = make_pet_bottle(0.5);
  const MeshInfo unit_info = info_of(unit_bottle);
  const double height = unit_info.bbox_max.z() - unit_info.bbox_min.z();
  Eigen::Isometry3d scale = Eigen::Isometry3d::Identity();
  scale.linear() *= 2.3 / height;
  const Mesh bottle = transformed(unit_bottle, scale);
  const MeshInfo info = info_of(bottle);
  const Segmentation segmentation = segment(bottle, {});
  const PlanningContext context = make_planning_context(bottle, segmentation);
  PlanOptions options;
  const PlanResult result = plan(context, options);
  const auto w = answer_warnings({.info = &info,
                                  .mesh = &bottle,
                                  .scene = &options.scene,
                                  .gripper = &options.gripper,
                                  .segmentation = &segmentation,
                                  .plan = &result});
  ASSERT_TRUE(result.grasps.empty()) << all(w);
  ASSERT_GE(w.size(), 2u) << all(w);
  EXPECT_EQ(w[0].rfind("no grasp: ", 0), 0u) << all(w);
  EXPECT_TRUE(has(w, "the object is 2.3 m across (the largest side of its bounding box), over 2 m"))
      << all(w);
}

TEST(Warnings, LengthsAreWrittenForPeople) {
  EXPECT_EQ(format_length(0.085), "85 mm");
  EXPECT_EQ(format_length(2.3), "2.3 m");
  EXPECT_EQ(format_length(0.0004), "0.4 mm");
  EXPECT_EQ(format_length(0), "0 mm");
}

}  // namespace
}  // namespace quadgrasp::api
