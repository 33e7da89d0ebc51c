// The planner against an independent referee (tests/support/referee.h): rigid flat
// pads pressed into the triangle mesh, no shared code with the contact models.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/referee.h"

namespace quadgrasp {
namespace {

using testing::referee_score;

struct PlannedMesh {
  Mesh mesh;
  Segmentation segmentation;
  PlanningContext context;
  PlanResult result;
};

std::unique_ptr<PlannedMesh> plan_mesh(Mesh mesh,
                                       ContactModelKind model = ContactModelKind::quadric,
                                       size_t max_grasps = 10) {
  auto p = std::make_unique<PlannedMesh>();
  p->mesh = std::move(mesh);
  p->segmentation = segment(p->mesh, SegmentationOptions{});
  p->context = make_planning_context(p->mesh, p->segmentation);
  PlanOptions options;
  options.max_grasps = max_grasps;
  options.contact_model = model;
  ThreadPool pool(2);
  p->result = plan(p->context, options, &pool);
  return p;
}

// The analytic suite and held-out shapes like it (other sizes, other proportions).
std::vector<std::pair<std::string, Mesh>> referee_meshes() {
  auto meshes = example_meshes();
  meshes.push_back({"small_sphere", make_sphere(0.03)});
  meshes.push_back({"flat_ellipsoid", make_ellipsoid({0.04, 0.035, 0.025})});
  meshes.push_back({"thin_cylinder", make_cylinder(0.02, 0.10)});
  meshes.push_back({"wide_hourglass", make_hourglass(0.025, 0.04, 0.05)});
  meshes.push_back({"flat_box", make_box({0.05, 0.07, 0.03})});
  return meshes;
}

TEST(Planner, ReportedScoresAgreeWithTheReferee) {
  const GripperParams gripper;
  int pads = 0, within_20 = 0, within_5 = 0;
  for (auto& [name, mesh] : referee_meshes()) {
    auto p = plan_mesh(mesh);
    ASSERT_FALSE(p->result.grasps.empty()) << name;
    double best_referee = 0, top_referee = 0;
    for (const Grasp& g : p->result.grasps) {
      const auto ref = referee_score(p->mesh, g.X_OG, gripper);
      EXPECT_NEAR(g.width_m, ref.width_m, 0.002) << name << " grasp " << g.rank;
      for (int i = 0; i < 2; ++i) {
        ASSERT_TRUE(ref.contacts[i].touched) << name;
        const double error =
            std::abs(g.contacts[i].e_n - ref.contacts[i].e_n_m) / ref.contacts[i].e_n_m;
        ++pads;
        if (error > 0.20)
          std::printf(
              "  %s grasp %d pad %d: e_n %.2f mm, referee %.2f mm (%s, %d regions; referee %d)\n",
              name.c_str(), g.rank, i, 1e3 * g.contacts[i].e_n, 1e3 * ref.contacts[i].e_n_m,
              std::string(to_string(g.source->type)).c_str(), g.contacts[i].regions,
              ref.contacts[i].regions);
        within_20 += error <= 0.20;
        within_5 += error <= 0.05;
      }
      best_referee = std::max(best_referee, ref.stability_index);
      if (g.rank == 0) top_referee = ref.stability_index;
    }
    EXPECT_GE(top_referee, 0.9 * best_referee)
        << name << ": the top-ranked grasp is not within 10 % of the best";
  }
  EXPECT_GE(within_20, 0.8 * pads) << within_20 << " of " << pads << " pads within 20 %";
  EXPECT_GE(within_5, 0.9 * pads) << within_5 << " of " << pads << " pads within 5 % (the target)";
  RecordProperty("pads", pads);
  RecordProperty("within_5_percent", within_5);
  std::printf("e_n against the referee: %d of %d pads within 20 %%, %d within 5 %%\n", within_20,
              pads, within_5);
}

// A side grasp through the axis of a surface of revolution at height z: approach along
// -x_O... closing along y_O, the pad width along z (the axis).
Eigen::Isometry3d side_grasp_through_axis(double z) {
  return grasp_pose({0, 0, z}, {-1, 0, 0}, {0, 1, 0});
}

struct ScoreCase {
  const char* name;
  Mesh mesh;
  double z;
  double tolerance;
  ContactCondition condition;
};

TEST(Planner, ScoreOfASideGraspMatchesTheReferee) {
  const GripperParams gripper;
  const WaistTruth waist = pet_bottle_waist();
  std::vector<ScoreCase> cases;
  cases.push_back({"sphere", make_sphere(0.04), 0.0, 0.05, ContactCondition::CC1});
  cases.push_back({"cylinder", make_cylinder(0.03, 0.12), 0.0, 0.05, ContactCondition::CC1});
  cases.push_back(
      {"hourglass waist", make_hourglass(0.02, 0.03, 0.05), 0.0, 0.05, ContactCondition::CC1});
  cases.push_back({"bottle waist", make_pet_bottle(), waist.z_m, 0.10, ContactCondition::CC2});
  cases.push_back({"bottle body", make_pet_bottle(), 0.035, 0.10, ContactCondition::CC1});
  for (auto& c : cases) {
    const Segmentation s = segment(c.mesh, SegmentationOptions{});
    const PlanningContext context = make_planning_context(c.mesh, s);
    const ScoreResult r = score(context, side_grasp_through_axis(c.z), std::nullopt, gripper,
                                ContactModelKind::quadric);
    ASSERT_EQ(r.reject, RejectReason::none) << c.name;
    const auto ref = referee_score(c.mesh, side_grasp_through_axis(c.z), gripper);
    EXPECT_NEAR(r.grasp.stability_index, ref.stability_index, c.tolerance * ref.stability_index)
        << c.name;
    EXPECT_NEAR(r.grasp.width_m, ref.width_m, 0.002) << c.name;
    for (int i = 0; i < 2; ++i) {
      EXPECT_EQ(r.grasp.contacts[i].condition, c.condition) << c.name << " pad " << i;
      EXPECT_EQ(ref.contacts[i].regions, c.condition == ContactCondition::CC2 ? 2 : 1)
          << c.name << " (referee)";
    }
  }
}

TEST(Planner, ScoringThePlansTopGraspReproducesItsIndex) {
  int named = 0;  // pads whose stress model is not `general`
  for (const char* name : {"pet_bottle", "tokkuri", "snowman", "box"}) {
    Mesh mesh;
    for (auto& [n, m] : example_meshes())
      if (n == name) mesh = m;
    auto p = plan_mesh(mesh);
    ASSERT_FALSE(p->result.grasps.empty());
    const Grasp& top = p->result.grasps[0];
    const ScoreResult r =
        score(p->context, top.X_OG, top.source, GripperParams{}, ContactModelKind::quadric);
    ASSERT_EQ(r.reject, RejectReason::none) << name;
    EXPECT_NEAR(r.grasp.stability_index, top.stability_index, 0.01 * top.stability_index) << name;
    // The returned contacts are the mesh model's, stress models named (the screening's
    // are not): the same as scoring the pose on it.
    for (int k = 0; k < 2; ++k) {
      EXPECT_EQ(top.contacts[k].stress_model, r.grasp.contacts[k].stress_model) << name << k;
      named += top.contacts[k].stress_model != StressModel::general;
    }
  }
  EXPECT_GT(named, 0);
}

TEST(Planner, BottleWaistSideGraspIsCC2AndBeatsTheBodySideGrasps) {
  // Among side grasps (approach across the axis), the best is on the waist, both pads
  // in two patches; the axial grasps (approach along the axis) are for the collision
  // filter and the table to judge.
  auto p = plan_mesh(make_pet_bottle(), ContactModelKind::quadric, 200);
  const Grasp* best_side = nullptr;
  for (const Grasp& g : p->result.grasps) {
    if (std::abs(g.X_OG.linear().col(2).z()) > 0.1) continue;  // not a side grasp
    if (!best_side || g.stability_index > best_side->stability_index) best_side = &g;
  }
  ASSERT_NE(best_side, nullptr);
  EXPECT_NEAR(best_side->X_OG.translation().z(), pet_bottle_waist().z_m, 0.008);
  for (const PadContact& c : best_side->contacts) EXPECT_EQ(c.condition, ContactCondition::CC2);
}

TEST(Planner, EveryCandidateIsAccountedFor) {
  auto p = plan_mesh(make_snowman(0.035, 0.026, 0.05), ContactModelKind::quadric, 1000);
  const PlanStats& s = p->result.stats;
  size_t rejected = s.duplicates;
  for (const auto& [reason, n] : s.rejected) rejected += n;
  EXPECT_EQ(s.returned, p->result.grasps.size());
  // With max_grasps above the survivors every alive seed is refined and returned unless
  // it repeats another: returned, rejected and duplicates add up to the candidates.
  ASSERT_LT(s.returned, 1000u) << "max_grasps cut the list: the sum below would not close";
  EXPECT_EQ(s.returned + rejected, s.candidates);
  EXPECT_GT(s.returned, 0u);
  std::printf("snowman: %zu candidates = %zu returned + %zu duplicates", s.candidates, s.returned,
              s.duplicates);
  for (const auto& [reason, n] : s.rejected)
    std::printf(" + %zu %s", n, std::string(to_string(reason)).c_str());
  std::printf("\n");
  for (size_t i = 1; i < p->result.grasps.size(); ++i)
    EXPECT_GE(p->result.grasps[i - 1].stability_index, p->result.grasps[i].stability_index);
}

TEST(Planner, MeshContactModelAgreesWithTheQuadricModel) {
  auto quadric = plan_mesh(make_hourglass(0.02, 0.03, 0.05), ContactModelKind::quadric, 4);
  auto mesh = plan_mesh(make_hourglass(0.02, 0.03, 0.05), ContactModelKind::mesh, 4);
  ASSERT_FALSE(quadric->result.grasps.empty());
  ASSERT_FALSE(mesh->result.grasps.empty());
  EXPECT_NEAR(quadric->result.grasps[0].stability_index, mesh->result.grasps[0].stability_index,
              0.05 * mesh->result.grasps[0].stability_index);
}

TEST(Planner, GraspsTooWideForTheStrokeAreRejected) {
  GripperParams small;
  small.max_opening = 0.05;  // narrower than the 80 mm sphere
  const Mesh sphere = make_sphere(0.04);
  const Segmentation s = segment(sphere, SegmentationOptions{});
  const PlanningContext context = make_planning_context(sphere, s);
  PlanOptions options;
  options.gripper = small;
  const PlanResult r = plan(context, options);
  EXPECT_TRUE(r.grasps.empty());
  // The open pads start inside the sphere: rejected for width, whether or not they see
  // a surface ahead (none: nothing is "not touched on the way in").
  EXPECT_GT(r.stats.rejected.at(RejectReason::width), 0u);
  EXPECT_EQ(r.stats.rejected.at(RejectReason::no_contact), 0u);
  EXPECT_EQ(r.stats.too_thin, 0u) << "wider than the stroke, not too thin";
}

// A 2 mm plate: the pads close on its faces, but pressed 2 mm deep each (closing_depth)
// they would pass each other, so the seeds are rejected for width as too thin, 2 mm
// thin; with 0.9 mm of closing depth they pinch it.
TEST(Planner, APartThinnerThanTwiceTheClosingDepthIsTooThin) {
  const Mesh plate = make_box({0.1, 0.06, 0.002});
  const Segmentation s = segment(plate, SegmentationOptions{});
  const PlanningContext context = make_planning_context(plate, s);
  PlanOptions options;
  const PlanResult r = plan(context, options);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_GT(r.stats.too_thin, 0u);
  EXPECT_EQ(r.stats.too_thin, r.stats.rejected.at(RejectReason::width));
  EXPECT_NEAR(r.stats.thinnest_m, 0.002, 1e-6);
  options.gripper.closing_depth = 0.0009;
  const PlanResult pinched = plan(context, options);
  ASSERT_FALSE(pinched.grasps.empty());
  EXPECT_NEAR(pinched.grasps[0].width_m, 0.002, 1e-6);
  EXPECT_EQ(pinched.stats.too_thin, 0u);
}

// The largest cluster of a level: a cup's or a tumbler's side.
const Cluster& largest_cluster(const SegmentationLevel& level) {
  return *std::max_element(
      level.clusters.begin(), level.clusters.end(),
      [](const Cluster& a, const Cluster& b) { return a.area_m2 < b.area_m2; });
}

// A tumbler, 61.5 mm across at the bottom and 63 mm at the top, 100 mm tall: its side is
// an exact cone, which the segmentation calls "other" (DESIGN §1.3), and before the
// tapered candidates it got no grasp at all. Now it is held across its side, its pads'
// width along the axis, each pad first touching at its wider edge; and so slight a
// taper holds within 3 % of a straight cylinder as wide as its top.
TEST(Planner, ATaperedTumblerIsHeldAcrossItsSideAsACylinderNearlyIs) {
  const double r0 = 0.03075, r1 = 0.0315, height = 0.1;
  const auto radius = [&](double z) { return r0 + (r1 - r0) * z / height; };
  const Mesh tumbler = make_revolution({radius, 0, height}, 40, 96);
  const Segmentation s = segment(tumbler, SegmentationOptions{});
  for (const auto& level : s.levels) {
    ASSERT_EQ(largest_cluster(level).form.type, QuadricType::other)
        << "the side is not a cone: not this test";
  }
  const PlanningContext context = make_planning_context(tumbler, s);
  const PlanOptions options;
  const PlanResult r = plan(context, options);
  ASSERT_FALSE(r.grasps.empty());
  const Grasp& best = r.grasps[0];
  ASSERT_TRUE(best.source);
  EXPECT_EQ(best.source->type, GraspSourceType::tapered);
  const Eigen::Vector3d p = best.X_OG.translation();
  EXPECT_LT(p.head<2>().norm(), 1e-4) << "on the axis";
  EXPECT_NEAR(best.X_OG.linear().col(2).z(), 0, 1e-9) << "the approach across the axis";
  EXPECT_NEAR(best.X_OG.linear().col(0).z(), 0, 1e-9) << "the closing across the axis";
  const double wide_edge = std::min(height, p.z() + options.gripper.pad_width / 2);
  EXPECT_NEAR(best.width_m, 2 * radius(wide_edge), 2e-4);
  // The independent referee (rasterised pads, no rays, no fitted surface) agrees.
  const auto ref = referee_score(tumbler, best.X_OG, options.gripper);
  EXPECT_NEAR(best.width_m, ref.width_m, 1e-4);
  EXPECT_NEAR(best.stability_index / ref.stability_index, 1, 0.02);

  const Mesh cylinder = make_cylinder(r1, height);
  const Segmentation sc = segment(cylinder, SegmentationOptions{});
  const PlanResult straight = plan(make_planning_context(cylinder, sc), options);
  ASSERT_FALSE(straight.grasps.empty());
  EXPECT_NEAR(best.stability_index / straight.grasps[0].stability_index, 1, 0.03);
}

// A cereal box (190 × 70 × 280 mm) and a plate (200 mm across, 15 mm thick): the
// faces that fit the stroke are too broad for the fingers to reach their centre from
// any side, and both got no grasp (every pose at the centre collided). Each is now held
// at the edges of its broad faces, the TCP 36 mm in (finger_length − pad_length/2 −
// clearance) along the approach.
TEST(Planner, ACerealBoxAndAPlateAreHeldAtTheEdgesOfTheirBroadFaces) {
  const PlanOptions options;
  const GripperParams& g = options.gripper;
  const double depth = g.finger_length - g.pad_length / 2 - g.clearance;
  const Mesh box = make_box({0.19, 0.07, 0.28});
  const Mesh plate = make_cylinder(0.1, 0.015);
  for (const auto& [mesh, thickness] : {std::pair{&box, 0.07}, std::pair{&plate, 0.015}}) {
    const Segmentation s = segment(*mesh, SegmentationOptions{});
    const PlanResult r = plan(make_planning_context(*mesh, s), options);
    ASSERT_FALSE(r.grasps.empty());
    for (const Grasp& grasp : r.grasps) {
      EXPECT_NEAR(grasp.width_m, thickness, 1e-6);
      // From the centre out to the TCP against the approach: an edge's distance less the
      // depth the fingers reach (the box's 95 and 140 mm half-sides, the plate's radius).
      const double out = -grasp.X_OG.translation().dot(grasp.X_OG.linear().col(2));
      const bool at_an_edge = mesh == &box ? std::abs(out - (0.095 - depth)) < 1e-6 ||
                                                 std::abs(out - (0.14 - depth)) < 1e-6
                                           : std::abs(out - (0.1 - depth)) < 2e-3;
      EXPECT_TRUE(at_an_edge) << out;
    }
  }
}

// The 12-triangle 50 mm cube (and a flat 160 mm square box, held at its edges), turned
// 30° about z, segmented for real: every grasp approaches along a side of the faces it
// holds, never at 45° to them (a square face's form axes are any two in its plane),
// and a flat box's edge grasps sit at the middle of an edge (within refinement's slide
// of half a pad's width), not near a corner.
TEST(Planner, SquareFacesAreApproachedAlongTheirSides) {
  const Eigen::Isometry3d X(
      Eigen::AngleAxisd(30 * std::numbers::pi / 180, Eigen::Vector3d::UnitZ()));
  for (const Eigen::Vector3d& size :
       {Eigen::Vector3d(0.05, 0.05, 0.05), Eigen::Vector3d(0.16, 0.16, 0.06)}) {
    const Mesh box = transformed(make_box(size, 1e-6), X);
    ASSERT_EQ(box.faces.size(), 12u);
    const Segmentation s = segment(box, SegmentationOptions{});
    const PlanResult r = plan(make_planning_context(box, s), PlanOptions{});
    ASSERT_FALSE(r.grasps.empty()) << size.transpose();
    for (const Grasp& g : r.grasps) {
      const Eigen::Vector3d approach_L = X.linear().transpose() * g.X_OG.linear().col(2);
      EXPECT_NEAR(approach_L.cwiseAbs().maxCoeff(), 1.0, 1e-9)
          << size.transpose() << ": approach " << approach_L.transpose() << " in the box's frame";
      // Off the box's centre line only by refinement's slide along the pads' width.
      const Eigen::Vector3d p_L = X.inverse() * g.X_OG.translation();
      const Eigen::Vector3d sideways = p_L - p_L.dot(approach_L) * approach_L;
      EXPECT_LE(sideways.norm(), PlanOptions{}.gripper.pad_width / 2 + 1e-9)
          << size.transpose() << ": TCP " << p_L.transpose();
    }
  }
}

// A bottle cap (30 mm across, 15 mm tall) on a table: from the side the 22 mm pad
// overhangs it into the table, and every pose was an obstacle. It is taken from above,
// the pads across its diameter, their lower ends above the table.
TEST(Planner, ABottleCapOnATableIsTakenFromAbove) {
  const double height = 0.015;
  Mesh cap = make_cylinder(0.015, height);
  for (auto& v : cap.vertices) v.z() += height / 2;  // standing on z = 0
  const Segmentation s = segment(cap, SegmentationOptions{});
  PlanOptions options;
  options.scene.obstacles.push_back(
      ObstaclePlane{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  const PlanResult r = plan(make_planning_context(cap, s), options);
  ASSERT_FALSE(r.grasps.empty());
  for (const Grasp& g : r.grasps) {
    EXPECT_NEAR(g.X_OG.linear().col(2).z(), -1, 1e-9) << "from above";
    EXPECT_NEAR(g.width_m, 0.03, 1e-3);
    EXPECT_GE(g.X_OG.translation().z() - options.gripper.pad_length / 2, 0) << "above the table";
  }
}

// A cup 54 mm across at the bottom and 80 mm at the top, at the origin and 583 m from
// it with its coordinates rounded to float32 as an STL stores them (~30 µm of noise):
// the noisy side fits a hyperboloid without its waist rather than a cone, and is held
// across its side all the same, as well as at the origin.
TEST(Planner, ACupFarFromTheOriginIsHeldAsAtTheOrigin) {
  const auto radius = [](double z) { return 0.027 + 0.013 * z / 0.09; };
  const Mesh cup = make_revolution({radius, 0, 0.09}, 10, 96);
  const Eigen::Vector3d far(500, -300, 20);
  Mesh moved = cup;
  for (auto& v : moved.vertices) v = (v + far).cast<float>().cast<double>();
  const PlanOptions options;
  double index[2];
  for (const Mesh* m : {&cup, static_cast<const Mesh*>(&moved)}) {
    const Segmentation s = segment(*m, SegmentationOptions{});
    ASSERT_EQ(largest_cluster(s.levels[0]).form.type,
              m == &cup ? QuadricType::other : QuadricType::one_sheet_hyperboloid)
        << "not the fits this test is about";
    const PlanResult r = plan(make_planning_context(*m, s), options);
    ASSERT_FALSE(r.grasps.empty()) << (m == &cup ? "at the origin" : "far away");
    ASSERT_TRUE(r.grasps[0].source);
    EXPECT_EQ(r.grasps[0].source->type, GraspSourceType::tapered);
    const Eigen::Vector3d p =
        r.grasps[0].X_OG.translation() - (m == &cup ? Eigen::Vector3d::Zero() : far);
    EXPECT_LT(p.head<2>().norm(), 1e-3) << "on the axis";
    EXPECT_NEAR(r.grasps[0].width_m, 2 * radius(std::min(0.09, p.z() + 0.011)), 3e-4);
    index[m == &cup ? 0 : 1] = r.grasps[0].stability_index;
  }
  EXPECT_NEAR(index[1] / index[0], 1, 0.01);
}

}  // namespace
}  // namespace quadgrasp

namespace quadgrasp {
namespace {

TEST(Planner, RepeatedPlansAreAnsweredFromTheMemoAndOptionsAreTheKey) {
  const Mesh mesh = make_hourglass(0.02, 0.03, 0.05, 0.5);
  const Segmentation s = segment(mesh, SegmentationOptions{});
  const PlanningContext context = make_planning_context(mesh, s);
  PlanOptions options;
  const PlanResult first = plan(context, options);
  const PlanResult again = plan(context, options);
  ASSERT_EQ(first.grasps.size(), again.grasps.size());
  for (size_t i = 0; i < first.grasps.size(); ++i)
    EXPECT_EQ(first.grasps[i].X_OG.matrix(), again.grasps[i].X_OG.matrix());
  EXPECT_EQ(first.grasps.size(), plan_uncached(context, options).grasps.size());
  // A hit, told apart from a recomputation: a copy of the context shares the memo, so
  // with its segmentation swapped for an empty one (no candidates at all) the same
  // options still get the remembered grasps, and only other options see the change.
  ASSERT_FALSE(first.grasps.empty());
  const Segmentation nothing;
  PlanningContext emptied = context;
  emptied.segmentation = &nothing;
  const PlanResult hit = plan(emptied, options);
  ASSERT_EQ(hit.grasps.size(), first.grasps.size()) << "not answered from the memo";
  EXPECT_EQ(hit.grasps[0].X_OG.matrix(), first.grasps[0].X_OG.matrix());
  EXPECT_TRUE(plan_uncached(emptied, options).grasps.empty());
  PlanOptions tighter = options;
  tighter.gripper.clearance += 0.001;
  EXPECT_TRUE(plan(emptied, tighter).grasps.empty()) << "other options were answered from the memo";
  options.gripper.friction = 1.0;  // another question, another answer
  const PlanResult other = plan(context, options);
  ASSERT_FALSE(other.grasps.empty());
  EXPECT_NEAR(other.grasps[0].stability_index, 2 * first.grasps[0].stability_index, 1e-9);
  options.max_grasps = 1;
  EXPECT_EQ(plan(context, options).grasps.size(), 1u);
}

// The same grasp on the same bottle 1 km from the origin (in each axis): the same index
// and the same epsilon (before: 0.0202 at the origin, 0.0026 far away, its torques taken
// about a centre of mass lost to cancellation).
TEST(Planner, EpsilonAndIndexDoNotDependOnWhereTheMeshSits) {
  Mesh bottle;
  for (auto& [n, m] : example_meshes())
    if (n == "pet_bottle") bottle = m;
  auto here = plan_mesh(bottle, ContactModelKind::quadric, 3);
  ASSERT_FALSE(here->result.grasps.empty());
  Eigen::Isometry3d X_FO = Eigen::Isometry3d::Identity();  // F: the far frame
  X_FO.translation() = Eigen::Vector3d(1000, 1000, 1000);
  const Mesh far = transformed(bottle, X_FO);
  const Segmentation far_segmentation = segment(far, SegmentationOptions{});
  const PlanningContext far_context = make_planning_context(far, far_segmentation);
  for (const Grasp& g : here->result.grasps) {
    const ScoreResult a =
        score(here->context, g.X_OG, std::nullopt, GripperParams{}, ContactModelKind::quadric);
    const ScoreResult b =
        score(far_context, X_FO * g.X_OG, std::nullopt, GripperParams{}, ContactModelKind::quadric);
    ASSERT_EQ(a.reject, RejectReason::none);
    ASSERT_EQ(b.reject, RejectReason::none);
    EXPECT_GT(a.grasp.epsilon, 0);
    EXPECT_NEAR(b.grasp.epsilon, a.grasp.epsilon, 0.01 * a.grasp.epsilon) << "grasp " << g.id;
    EXPECT_NEAR(b.grasp.stability_index, a.grasp.stability_index, 0.01 * a.grasp.stability_index)
        << "grasp " << g.id;
  }
}

}  // namespace
}  // namespace quadgrasp
