// The collision filter: each rejection reason on a constructed case, and an
// independent referee over every grasp planned with a table under the object.
#include <gtest/gtest.h>
#include <malloc.h>

#include <numbers>
#include <random>

#include <Eigen/Geometry>
#include <cmath>

#include "core/common/sanitizers.h"
#include "core/planning/collision_filter.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"

#include "tests/support/segmented_mesh.h"

namespace quadgrasp {
namespace {

using Prepared = SegmentedMesh;
std::unique_ptr<Prepared> prepare(Mesh mesh) {
  return segment_for_planning(std::move(mesh));
}

CollisionPart part(const Prepared& p, const Eigen::Isometry3d& X_OG, double width,
                   const GripperParams& g, const Scene& scene = {}) {
  const auto obstacles = make_scene_collision_model(scene);
  return first_collision(*p.context.collision, p.context.mesh_surface.bvh, obstacles.get(),
                         scene.object_pose(), X_OG, width, g);
}

Scene table_at(double z) {
  Scene s;
  s.obstacles.push_back(ObstaclePlane{Eigen::Vector3d(0, 0, z), Eigen::Vector3d::UnitZ()});
  return s;
}

// Two solids in one mesh.
Mesh merged(const Mesh& a, const Mesh& b) {
  Mesh m = a;
  const int32_t offset = int32_t(a.vertices.size());
  m.vertices.insert(m.vertices.end(), b.vertices.begin(), b.vertices.end());
  for (Face f : b.faces) m.faces.push_back({f[0] + offset, f[1] + offset, f[2] + offset});
  return m;
}

// A stem (r = 10 mm, z = 0..50 mm) with a post beside it at x = 22..38 mm: gripping the
// stem from +x, the pads (along x = ±19 mm) miss the post but the finger roots behind
// them (x = 19..41 mm) run through it.
Mesh make_stem_and_post() {
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity(), beside = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, 0.025);
  beside.translation() = Eigen::Vector3d(0.030, 0, 0.025);
  return merged(transformed(make_cylinder(0.010, 0.05), up),
                transformed(make_box({0.016, 0.04, 0.05}), beside));
}

// The count the mesh cache charges for the FCL model against what the allocator says
// the model keeps: the heap in use (and mmapped) after the build less before it.
TEST(CollisionFilter, TheModelsByteCountIsWhatTheHeapHolds) {
  if (kSanitizerBuild)
    GTEST_SKIP() << "the sanitizers' allocator is not glibc's: mallinfo2 misses it";
  const Mesh mesh = make_pet_bottle(1.0);  // 19k faces
  auto in_use = [] {
    const struct mallinfo2 m = mallinfo2();
    return m.uordblks + m.hblkhd;
  };
  const size_t before = in_use();
  auto model = make_object_collision_model(mesh);
  const size_t held = in_use() - before;
  const size_t counted = object_collision_model_bytes(*model);
  EXPECT_NEAR(double(counted), double(held), 0.02 * double(held))
      << counted / mesh.faces.size() << " B a face counted, " << held / mesh.faces.size()
      << " held";
  // OBB nodes in float: 2 a face, 72 B each (136 in double).
  EXPECT_GT(counted, 140 * mesh.faces.size());
  EXPECT_LT(counted, 250 * mesh.faces.size());
}

TEST(CollisionFilter, FingerThroughANeighbouringSurface) {
  const auto p = prepare(make_stem_and_post());
  const GripperParams g;
  const Eigen::Isometry3d from_post_side = grasp_pose({0, 0, 0.025}, {-1, 0, 0}, {0, 1, 0});
  const Eigen::Isometry3d from_far_side = grasp_pose({0, 0, 0.025}, {1, 0, 0}, {0, 1, 0});
  EXPECT_EQ(part(*p, from_post_side, 0.020, g), CollisionPart::finger_at_grasp);
  EXPECT_EQ(part(*p, from_far_side, 0.020, g), CollisionPart::none);
  const auto score_of = [&](const Eigen::Isometry3d& X_OG) {
    return score(p->context, X_OG, std::nullopt, g, ContactModelKind::quadric);
  };
  EXPECT_EQ(score_of(from_post_side).reject, RejectReason::collision);
  const ScoreResult far = score_of(from_far_side);
  EXPECT_EQ(far.reject, RejectReason::none);
  EXPECT_NEAR(far.grasp.width_m, 0.020, 0.0005);
}

TEST(CollisionFilter, PalmWhollyInsideTheObjectIsACollision) {
  // A slab 60 mm thick and 200 mm wide; a small palm at the TCP's depth lies wholly
  // inside it, touching no face: FCL alone would miss it.
  const auto p = prepare(make_box({0.06, 0.2, 0.2}));
  GripperParams g;
  g.palm_size = {0.02, 0.02, 0.02};
  EXPECT_EQ(part(*p, grasp_pose({0, 0, 0}, {0, 0, -1}, {1, 0, 0}), 0.06, g),
            CollisionPart::contained);
  // From the slab's edge the palm stays outside.
  EXPECT_EQ(part(*p, grasp_pose({0, 0, 0.095}, {0, 0, -1}, {1, 0, 0}), 0.06, g),
            CollisionPart::none);
}

TEST(CollisionFilter, AnObjectFarFromTheOriginIsCheckedToTheMicrometre) {
  // FCL's model is in float, in a frame at the mesh's centre: a block 1 µm in front of
  // the palm is clear of it and 1 µm into it is not, at the origin as 600 m from it
  // (where a float has 61 µm between neighbours: a model in O itself would blur both).
  const GripperParams g;
  const double z_root = g.pad_length / 2 - g.finger_length;  // the palm's front face, G
  for (const Eigen::Vector3d& far :
       {Eigen::Vector3d(0, 0, 0), Eigen::Vector3d(583.1, -271.7, 96.3)})
    for (double gap : {1e-6, -1e-6}) {
      // A 20 mm block between the fingers (open at 60 mm), its face `gap` before the palm.
      Eigen::Isometry3d X_OB = Eigen::Isometry3d::Identity();
      X_OB.translation() = far + Eigen::Vector3d(0, 0, z_root + gap + 0.01);
      const auto p = prepare(transformed(make_box({0.02, 0.02, 0.02}), X_OB));
      Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
      X_OG.translation() = far;
      EXPECT_EQ(part(*p, X_OG, 0.06, g),
                gap > 0 ? CollisionPart::none : CollisionPart::palm_at_grasp)
          << "gap " << gap << " m, " << far.norm() << " m from the origin";
    }
}

TEST(CollisionFilter, TableInTheApproachPath) {
  // A sphere 80 mm above a table, grasped from below: at the grasp the palm is 9 mm
  // above the table, but coming in from 50 mm further down it passes through it.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0, 0, 0.08);
  const auto p = prepare(transformed(make_sphere(0.04), X));
  GripperParams g;
  const Eigen::Isometry3d X_OG = grasp_pose({0, 0, 0.08}, {0, 0, 1}, {1, 0, 0});
  EXPECT_EQ(part(*p, X_OG, 0.08, g, table_at(0)), CollisionPart::obstacle);
  g.pregrasp_distance = 0;
  EXPECT_EQ(part(*p, X_OG, 0.08, g, table_at(0)), CollisionPart::none);
}

TEST(CollisionFilter, NoCollisionFreeGraspIsAnEmptyAnswerWithReasons) {
  // A table above the middle of the bottle and one below it: nothing fits.
  const auto p = prepare(make_pet_bottle(0.5));
  PlanOptions options;
  options.scene = table_at(0);
  options.scene.obstacles.push_back(
      ObstaclePlane{Eigen::Vector3d(0, 0, 0.02), -Eigen::Vector3d::UnitZ()});
  options.scene.obstacles.push_back(
      ObstacleBox{Eigen::Isometry3d::Identity(), Eigen::Vector3d(1, 1, 0.02)});
  const PlanResult r = plan(p->context, options);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_GT(r.stats.rejected.at(RejectReason::obstacle), 0u);
  EXPECT_EQ(r.stats.returned, 0u);
}

// The referee: DESIGN §3's boxes written out again here, and the object's surface
// sampled densely (vertices, edge midpoints, face centroids).
struct RefereeBox {
  Eigen::Vector3d lo, hi;  // in G
};
std::vector<RefereeBox> design_boxes(const GripperParams& g, double W, double sweep) {
  std::vector<RefereeBox> boxes;
  const double z_tip = g.pad_length / 2, z_root = g.pad_length / 2 - g.finger_length;
  for (int k : {1, -1}) {
    const double a = k * W / 2, b = k * (W / 2 + g.finger_thickness);
    boxes.push_back({{std::min(a, b), -g.pad_width / 2, z_root - sweep},
                     {std::max(a, b), g.pad_width / 2, z_tip}});
  }
  boxes.push_back({{-g.palm_size[0] / 2, -g.palm_size[1] / 2, z_root - g.palm_size[2] - sweep},
                   {g.palm_size[0] / 2, g.palm_size[1] / 2, z_root}});
  return boxes;
}

std::vector<Eigen::Vector3d> surface_samples(const Mesh& m) {
  std::vector<Eigen::Vector3d> s = m.vertices;
  for (const Face& f : m.faces) {
    const auto &a = m.vertices[f[0]], &b = m.vertices[f[1]], &c = m.vertices[f[2]];
    s.push_back((a + b + c) / 3);
    s.push_back((a + b) / 2);
    s.push_back((b + c) / 2);
    s.push_back((c + a) / 2);
  }
  return s;
}

TEST(CollisionFilter, RefereeChecksEveryGraspWithATable) {
  const GripperParams g;
  for (const char* name : {"pet_bottle", "box", "tokkuri", "snowman", "hourglass"}) {
    Mesh mesh;
    for (auto& [n, m] : example_meshes())
      if (n == name) mesh = m;
    double z_min = 1e9;
    for (const auto& v : mesh.vertices) z_min = std::min(z_min, v.z());
    const auto p = prepare(mesh);
    PlanOptions options;
    options.scene = table_at(z_min);
    options.max_grasps = 20;
    ThreadPool pool(2);
    const PlanResult r = plan(p->context, options, &pool);
    ASSERT_FALSE(r.grasps.empty()) << name;
    const auto samples = surface_samples(p->mesh);
    for (const Grasp& grasp : r.grasps) {
      const Eigen::Isometry3d X_GO = grasp.X_OG.inverse();
      // No box below the table at the grasp or anywhere on the approach.
      for (const auto& box : design_boxes(g, grasp.width_m + 2 * g.clearance, g.pregrasp_distance))
        for (int corner = 0; corner < 8; ++corner) {
          const Eigen::Vector3d c((corner & 1) ? box.hi.x() : box.lo.x(),
                                  (corner & 2) ? box.hi.y() : box.lo.y(),
                                  (corner & 4) ? box.hi.z() : box.lo.z());
          EXPECT_GE((grasp.X_OG * c).z(), z_min - 1e-9) << name << " grasp " << grasp.rank;
        }
      const auto at_grasp = design_boxes(g, grasp.width_m, 0);
      const auto approach = design_boxes(
          g, std::min(grasp.width_m + 2 * g.clearance, g.max_opening), g.pregrasp_distance);
      int inside_at_grasp = 0, inside_approach = 0;
      for (const auto& s_O : samples) {
        const Eigen::Vector3d s = X_GO * s_O;
        for (size_t b = 0; b < at_grasp.size(); ++b) {
          RefereeBox box = at_grasp[b];
          // The pads' soft layer: the first 0.5 mm of each finger from its pad face.
          if (b == 0) box.lo.x() += 0.0005;
          if (b == 1) box.hi.x() -= 0.0005;
          if ((s.array() > box.lo.array()).all() && (s.array() < box.hi.array()).all())
            ++inside_at_grasp;
        }
        for (const auto& box : approach)
          if ((s.array() > box.lo.array()).all() && (s.array() < box.hi.array()).all())
            ++inside_approach;
      }
      EXPECT_EQ(inside_at_grasp, 0)
          << name << " grasp " << grasp.rank << ": object inside the fingers or palm";
      EXPECT_EQ(inside_approach, 0)
          << name << " grasp " << grasp.rank << ": object in the approach path";
    }
    if (std::string(name) == "box")
      for (const Grasp& grasp : r.grasps) {
        EXPECT_EQ(grasp.source->type, GraspSourceType::plane_pair);
        EXPECT_LE(grasp.X_OG.linear().col(2).z(), 0.1) << "approach from below the table";
      }
    if (std::string(name) == "pet_bottle") {
      EXPECT_NEAR(r.grasps[0].X_OG.translation().z(), pet_bottle_waist().z_m, 0.008);
      for (const PadContact& c : r.grasps[0].contacts)
        EXPECT_EQ(c.condition, ContactCondition::CC2);
    }
  }
}

// palm_blocks_every_width() lets the planner skip a blocked seed's backed-off contacts:
// where it holds, every width and re-centring a contact could give the grasp must be a
// collision or an obstacle. Checked on poses all around the bottle on a table (random
// positions and orientations), each against widths and re-centrings across their range;
// it must also hold for many poses, or it saves nothing.
TEST(CollisionFilter, APalmThatBlocksEveryWidthBlocksEveryGrasp) {
  const auto p = prepare(make_pet_bottle(0.5));
  const Scene scene = table_at(0);
  const auto obstacles = make_scene_collision_model(scene);
  const GripperParams g;
  const double w_min = g.min_opening + 2 * g.closing_depth;
  const double s_max = g.max_opening / 2 - w_min / 2;
  std::mt19937 random(12);
  std::uniform_real_distribution<double> unit(-1, 1);
  int blocking = 0, free = 0;
  for (int trial = 0; trial < 400; ++trial) {
    Eigen::Isometry3d X_OG = Eigen::Isometry3d::Identity();
    X_OG.linear() =
        Eigen::Quaterniond(
            Eigen::Vector4d(unit(random), unit(random), unit(random), unit(random)).normalized())
            .toRotationMatrix();
    X_OG.translation() =
        Eigen::Vector3d(0.06 * unit(random), 0.06 * unit(random), 0.11 + 0.12 * unit(random));
    if (!palm_blocks_every_width(*p->context.collision, obstacles.get(), scene.object_pose(), X_OG,
                                 g)) {
      ++free;
      continue;
    }
    ++blocking;
    for (double width : {w_min, (w_min + g.max_opening) / 2, g.max_opening})
      for (double s : {-0.999 * s_max, -s_max / 3, 0.0, s_max / 2, 0.999 * s_max}) {
        const Eigen::Isometry3d X = X_OG * Eigen::Translation3d(s, 0, 0);
        EXPECT_NE(part(*p, X, width, g, scene), CollisionPart::none)
            << "trial " << trial << ", width " << width << ", s " << s;
      }
  }
  EXPECT_GT(blocking, 40);
  EXPECT_GT(free, 40);
  // Far from everything, nothing blocks.
  Eigen::Isometry3d far = Eigen::Isometry3d::Identity();
  far.translation() = Eigen::Vector3d(1, 0, 1);
  EXPECT_FALSE(
      palm_blocks_every_width(*p->context.collision, obstacles.get(), scene.object_pose(), far, g));
}

TEST(CollisionFilter, GripperBoxesFollowTheDesign) {
  const GripperParams g;
  const auto boxes = gripper_boxes(g, 0.05);
  for (size_t b = 0; b < 3; ++b) {
    const auto ref = design_boxes(g, 0.05, 0)[b];
    EXPECT_LT((boxes[b].X_GB.translation() - (ref.lo + ref.hi) / 2).norm(), 1e-12);
    EXPECT_LT((boxes[b].size - (ref.hi - ref.lo)).norm(), 1e-12);
  }
}

}  // namespace
}  // namespace quadgrasp

namespace quadgrasp {
namespace {

// Held-out waisted bottles (not the analytic suite's): body, grip waist, shoulder and a
// neck of radius 12.5 mm, standing on a table. The top grasp holds the waist with both
// pads in two patches.
Mesh waisted_bottle(double body_r, double waist_r, double waist_z, double half_span,
                    double shoulder_z) {
  const double neck_r = 0.0125, neck_z = shoulder_z + 0.035, top = neck_z + 0.03;
  auto blend = [](double a, double b, double t) {
    return a + (b - a) * 0.5 * (1 - std::cos(std::numbers::pi * t));
  };
  RevolutionProfile profile;
  profile.radius = [=](double z) {
    if (std::abs(z - waist_z) < half_span)
      return blend(waist_r, body_r, std::abs(z - waist_z) / half_span);
    if (z <= shoulder_z) return body_r;
    if (z <= neck_z) return blend(body_r, neck_r, (z - shoulder_z) / (neck_z - shoulder_z));
    return neck_r;
  };
  profile.z_bottom = 0;
  profile.z_top = top;
  profile.knots_z = {waist_z - half_span, waist_z, waist_z + half_span, shoulder_z, neck_z};
  return make_revolution(profile, 130, 72);
}

TEST(CollisionFilter, OtherWaistedBottlesAreHeldAtTheirWaist) {
  struct Bottle {
    double body_r, waist_r, waist_z, half_span, shoulder_z;
  };
  for (const Bottle& b :
       {Bottle{0.032, 0.026, 0.07, 0.025, 0.15}, Bottle{0.036, 0.029, 0.11, 0.03, 0.19},
        Bottle{0.030, 0.025, 0.09, 0.022, 0.16}}) {
    const auto p =
        prepare(waisted_bottle(b.body_r, b.waist_r, b.waist_z, b.half_span, b.shoulder_z));
    PlanOptions options;
    options.scene = table_at(0);
    const PlanResult r = plan(p->context, options);
    ASSERT_FALSE(r.grasps.empty());
    EXPECT_NEAR(r.grasps[0].X_OG.translation().z(), b.waist_z, 0.008) << "waist at " << b.waist_z;
    for (const PadContact& c : r.grasps[0].contacts)
      EXPECT_EQ(c.condition, ContactCondition::CC2) << b.waist_z;
  }
}

}  // namespace
}  // namespace quadgrasp
