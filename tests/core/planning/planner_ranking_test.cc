// The planner's one ranking (core/planner.h): the answer for N grasps is the start of
// the answer for more, on any number of workers; no grasp without force closure unless
// asked for; a grasp's source names what its pads hold at the returned pose.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <numbers>

#include "core/import/mesh_import.h"
#include "core/planning/planner.h"
#include "core/planning/ranking.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/identical_plans.h"
#include "tests/support/segmented_mesh.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

using Prepared = SegmentedMesh;

// A shared real scan, prepared once for all the tests here; null without ../shared.
const Prepared* shared_scan(const std::string& name) {
  static std::map<std::string, std::unique_ptr<Prepared>> prepared;
  const auto shared = testing::shared_dir();
  if (!shared) return nullptr;
  auto& p = prepared[name];
  if (!p) {
    const std::string path = *shared + "/meshes/real/" + name;
    ImportOptions options;
    options.format = *mesh_format_from_filename(path);
    p = segment_for_planning(import_mesh(testing::read_file(path), options).mesh);
  }
  return p.get();
}

PlanResult plan_with(const Prepared& p, size_t max_grasps, int workers,
                     bool allow_non_force_closure = false) {
  PlanOptions options;
  options.max_grasps = max_grasps;
  options.allow_non_force_closure = allow_non_force_closure;
  ThreadPool pool(workers);
  return run_in_pool(pool, [&] { return plan_uncached(p.context, options, &pool); });
}

// small is the first grasps of large, exactly: the same poses, scores and labels.
void expect_prefix(const PlanResult& small, const PlanResult& large, size_t n,
                   const std::string& what) {
  ASSERT_EQ(small.grasps.size(), std::min(n, large.grasps.size())) << what;
  for (size_t i = 0; i < small.grasps.size(); ++i) {
    const Grasp &a = small.grasps[i], &b = large.grasps[i];
    EXPECT_EQ(a.X_OG.matrix(), b.X_OG.matrix()) << what << ", N = " << n << ", rank " << i;
    EXPECT_EQ(a.stability_index, b.stability_index) << what << ", N = " << n << ", rank " << i;
    EXPECT_EQ(a.epsilon, b.epsilon) << what << ", N = " << n << ", rank " << i;
    ASSERT_EQ(a.source.has_value(), b.source.has_value()) << what;
    if (a.source) {
      EXPECT_EQ(a.source->type, b.source->type) << what << ", N = " << n << ", rank " << i;
      EXPECT_EQ(a.source->clusters, b.source->clusters) << what << ", N = " << n << ", rank " << i;
    }
  }
}

void expect_top_n_is_a_prefix(const Prepared& p, const std::string& what) {
  const PlanResult fifty = plan_with(p, 50, 2);
  for (size_t n : {1, 2, 5}) expect_prefix(plan_with(p, n, 2), fifty, n, what);
}

TEST(PlannerRanking, TheTopNIsTheStartOfTheTopFiftyOnRealScans) {
  // The two scans where small N answered another best grasp (10.10 against 10.83 mm
  // on the spray bottle, 7.56 against 10.25 mm at rank 1 on the teapot).
  for (const char* name : {"ycb_windex_spray_bottle.ply", "gso_teapot.obj"}) {
    const auto p = shared_scan(name);
    if (!p) GTEST_SKIP() << "../shared is absent";
    expect_top_n_is_a_prefix(*p, name);
  }
}

TEST(PlannerRanking, OneAndTwoWorkersAnswerTheSame) {
  for (const char* name : {"snowman", "pet_bottle", "box"}) {
    Mesh mesh;
    for (auto& [n, m] : example_meshes())
      if (n == name) mesh = m;
    const auto p = segment_for_planning(mesh);
    const PlanResult one = plan_with(*p, 50, 1), two = plan_with(*p, 50, 2);
    expect_prefix(one, two, 50, name);
    expect_prefix(two, one, 50, name);
  }
}

void expect_force_closure_only(const Prepared& p, const std::string& what) {
  const PlanResult strict = plan_with(p, 50, 2);
  for (const Grasp& g : strict.grasps) EXPECT_GT(g.epsilon, 0) << what << " rank " << g.rank;
  // Asked for, the grasps without force closure come back, counted the same way.
  const PlanResult all = plan_with(p, 50, 2, true);
  size_t zero = 0;
  for (const Grasp& g : all.grasps) zero += !(g.epsilon > 0);
  EXPECT_EQ(all.stats.rejected.at(RejectReason::not_force_closure), zero) << what;
  // The force-closure grasps of the permissive answer, in order, start the strict one.
  PlanResult filtered;
  for (const Grasp& g : all.grasps)
    if (g.epsilon > 0) filtered.grasps.push_back(g);
  const size_t n = std::min(filtered.grasps.size(), strict.grasps.size());
  filtered.grasps.resize(n);
  expect_prefix(filtered, strict, n, what + " (force closure of allow_non_force_closure)");
}

TEST(PlannerRanking, OnTheGeneratedMeshesTheTopNIsTheStartOfTheTopFiftyAndAllAreForceClosure) {
  for (auto& [name, mesh] : example_meshes()) {
    const auto p = segment_for_planning(mesh);
    expect_top_n_is_a_prefix(*p, name);
    expect_force_closure_only(*p, name);
  }
}

TEST(PlannerRanking, NoGraspWithoutForceClosureUnlessAskedForOnTheTeapot) {
  // The teapot's best seed grasp has its two centres of pressure 38° off the closing
  // axis: outside the μ = 0.5 cone (epsilon 0).
  const auto p = shared_scan("gso_teapot.obj");
  if (!p) GTEST_SKIP() << "../shared is absent";
  expect_force_closure_only(*p, "gso_teapot");
  // Through the memo too: the option is part of its key.
  PlanOptions options;
  options.max_grasps = 50;
  const PlanResult strict = plan(p->context, options);
  options.allow_non_force_closure = true;
  const PlanResult all = plan(p->context, options);
  EXPECT_GT(all.stats.rejected.at(RejectReason::not_force_closure), 0u);
  EXPECT_GT(all.grasps.size(), strict.grasps.size());
  EXPECT_TRUE(std::any_of(all.grasps.begin(), all.grasps.end(),
                          [](const Grasp& g) { return g.epsilon == 0; }));
}

// A grasp labelled constriction holds the crease: each pad reaches across the
// source's common cutting plane.
void expect_constrictions_press_their_crease(const PlanResult& r, const std::string& what) {
  const GripperParams gripper;
  for (const Grasp& g : r.grasps) {
    if (!g.source || g.source->type != GraspSourceType::constriction) continue;
    ASSERT_TRUE(g.source->ccp) << what << " rank " << g.rank;
    const Eigen::Vector3d n_O = g.source->ccp->normal;
    const double reach = std::abs(g.X_OG.linear().col(1).dot(n_O)) * gripper.pad_width / 2 +
                         std::abs(g.X_OG.linear().col(2).dot(n_O)) * gripper.pad_length / 2;
    for (int i = 0; i < 2; ++i) {
      const Eigen::Vector3d p_O = g.X_OG * Eigen::Vector3d((i == 0 ? 0.5 : -0.5) * g.width_m, 0, 0);
      EXPECT_LE(std::abs((p_O - g.source->ccp->point).dot(n_O)), reach + 1e-4)
          << what << " rank " << g.rank;
      EXPECT_LE(std::abs((g.contacts[i].p_OC - g.source->ccp->point).dot(n_O)), gripper.pad_length)
          << what << " rank " << g.rank;
    }
  }
}

TEST(PlannerRanking, ConstrictionGraspsOnRealScansPressTheirCrease) {
  for (const char* name : {"gso_teapot.obj", "ycb_windex_spray_bottle.ply"}) {
    const auto p = shared_scan(name);
    if (!p) GTEST_SKIP() << "../shared is absent";
    expect_constrictions_press_their_crease(plan_with(*p, 50, 2), name);
  }
}

// The cluster under a pad's centre of pressure, at the source's level.
int32_t cluster_under(const Prepared& p, const Grasp& g, int pad) {
  const PadContact& c = g.contacts[pad];
  const RayHit hit = first_front_hit(p.context.mesh_surface.bvh, c.p_OC + 0.005 * c.n_O, -c.n_O);
  return hit.face < 0 ? -1 : p.context.cluster_of_face[g.source->level][hit.face];
}

TEST(PlannerRanking, SnowmanConstrictionGraspsPressTheCreaseAndTheOthersNameTheSphereTheyHold) {
  // Spheres r1 = 35 mm at z = 0 and r2 = 26 mm at z = 50 mm cross in the plane
  // z = (D² + r1² − r2²) / 2D = 30.49 mm.
  const double r1 = 0.035, r2 = 0.026, D = 0.05;
  const double crease_z = (D * D + r1 * r1 - r2 * r2) / (2 * D);
  const auto p = segment_for_planning(make_snowman(r1, r2, D));
  const PlanResult r = plan_with(*p, 200, 2);
  expect_constrictions_press_their_crease(r, "snowman");
  // The crease's seeds slide onto the upper sphere (DESIGN §1.5: a crease between
  // unequal spheres may be touched on one side only): side grasps whose TCP stayed
  // within 15 mm of the crease, labelled as the sphere they press.
  int slid_onto_the_upper_sphere = 0;
  for (const Grasp& g : r.grasps) {
    ASSERT_TRUE(g.source);
    if (g.source->type == GraspSourceType::ellipsoid) {
      ASSERT_EQ(g.source->clusters.size(), 1u);
      EXPECT_FALSE(g.source->ccp);
      // The cluster it names is the sphere both pads press: its fitted centre on the
      // pads' side of the crease, and the faces under the centres of pressure its own.
      const Cluster& held = p->segmentation.levels[g.source->level].clusters[g.source->clusters[0]];
      const double sphere_z = held.form.center.z() > crease_z - 0.005 ? D : 0.0;
      EXPECT_NEAR(held.form.center.z(), sphere_z, 0.003) << "rank " << g.rank;
      for (int i = 0; i < 2; ++i) {
        EXPECT_EQ(cluster_under(*p, g, i), g.source->clusters[0])
            << "rank " << g.rank << " pad " << i;
        EXPECT_EQ(g.contacts[i].p_OC.z() > crease_z, sphere_z > crease_z)
            << "rank " << g.rank << " pad " << i;
      }
      const bool side = std::abs(g.X_OG.linear().col(2).z()) < 0.1;
      if (side && sphere_z == D && std::abs(g.X_OG.translation().z() - crease_z) < 0.015)
        ++slid_onto_the_upper_sphere;
    }
  }
  EXPECT_GT(slid_onto_the_upper_sphere, 0);
}

// Issue 11: rank_by, min_separation and answers that do not depend on the run.

TEST(PlannerRanking, GraspAngleComparesPosesThroughTheGrippersHalfTurn) {
  const Eigen::Isometry3d A = grasp_pose({0, 0, 0.05}, {-1, 0, 0}, {0, 1, 0});
  auto turned = [&](double angle, const Eigen::Vector3d& axis_G) {
    Eigen::Isometry3d B = A;
    B.linear() = A.linear() * Eigen::AngleAxisd(angle, axis_G).toRotationMatrix();
    return B;
  };
  const double pi = std::numbers::pi;
  EXPECT_NEAR(grasp_angle_rad(A, turned(pi, Eigen::Vector3d::UnitZ())), 0, 1e-6);
  EXPECT_NEAR(grasp_angle_rad(A, turned(0.3, Eigen::Vector3d::UnitX())), 0.3, 1e-9);
  EXPECT_NEAR(grasp_angle_rad(A, turned(pi - 0.2, Eigen::Vector3d::UnitZ())), 0.2, 1e-9);
  EXPECT_NEAR(grasp_angle_rad(A, turned(pi / 2, Eigen::Vector3d::UnitZ())), pi / 2, 1e-9);
  // Too close only when both the position and the angle are within the separation.
  const MinSeparation s;  // 5 mm, 15°
  Eigen::Isometry3d B = turned(pi, Eigen::Vector3d::UnitZ());
  B.translation() += Eigen::Vector3d(0.004, 0, 0);
  EXPECT_TRUE(too_close(A, B, s));
  B.translation() += Eigen::Vector3d(0.002, 0, 0);
  EXPECT_FALSE(too_close(A, B, s));
  EXPECT_FALSE(too_close(A, turned(0.3, Eigen::Vector3d::UnitY()), s));
}

void expect_separated(const PlanResult& r, const MinSeparation& s, const std::string& what) {
  for (size_t i = 0; i < r.grasps.size(); ++i)
    for (size_t j = 0; j < i; ++j)
      EXPECT_FALSE(too_close(r.grasps[i].X_OG, r.grasps[j].X_OG, s))
          << what << ": ranks " << j << " and " << i << " "
          << 1e3 * (r.grasps[i].X_OG.translation() - r.grasps[j].X_OG.translation()).norm()
          << " mm, " << grasp_angle_rad(r.grasps[i].X_OG, r.grasps[j].X_OG) << " rad apart";
}

TEST(PlannerRanking, NoTwoReturnedGraspsAreCloserThanMinSeparation) {
  for (auto& [name, mesh] : example_meshes()) {
    const auto p = segment_for_planning(mesh);
    PlanOptions options;
    options.max_grasps = 50;
    const PlanResult r = plan_uncached(p->context, options);
    expect_separated(r, options.min_separation, name);
    // Wider apart, fewer grasps (the ones dropped counted as duplicates), still separated.
    PlanOptions wide = options;
    wide.min_separation = MinSeparation{0.02, 0.8};
    const PlanResult w = plan_uncached(p->context, wide);
    expect_separated(w, wide.min_separation, name + " (20 mm, 0.8 rad)");
    EXPECT_LE(w.grasps.size(), r.grasps.size()) << name;
    if (w.grasps.size() < r.grasps.size()) {
      EXPECT_GT(w.stats.duplicates, r.stats.duplicates) << name;
    }
    // The best grasp is the same: separation only drops grasps below a kept one.
    if (!r.grasps.empty()) {
      EXPECT_EQ(w.grasps.at(0).X_OG.matrix(), r.grasps[0].X_OG.matrix()) << name;
    }
  }
}

// The key each rank_by orders by, in the order it is documented (greater first).
double rank_key(const Grasp& g, RankBy rank_by) {
  switch (rank_by) {
    case RankBy::robust_index:
      return *g.robust_index;
    case RankBy::required_grip_force:
      return -*g.required_grip_force_N;
    case RankBy::epsilon:
      return g.epsilon;
    default:
      return g.stability_index;
  }
}

PlanOptions figure_options(const Prepared& p, RankBy rank_by) {
  PlanOptions options;
  options.max_grasps = 12;
  options.rank_by = rank_by;
  options.figures.load = ObjectLoad{0.35, p.context.mass.p_OOcm, {0, 0, -9.81}};
  options.figures.pose_tolerance = PoseTolerance{0.005, 0.05};
  double lowest_z = 1e300;  // a table under the object
  for (const Eigen::Vector3d& v : p.mesh.vertices) lowest_z = std::min(lowest_z, v.z());
  options.scene.obstacles.push_back(ObstaclePlane{{0, 0, lowest_z}, {0, 0, 1}});
  return options;
}

TEST(PlannerRanking, EachRankByOrdersTheAnswerByItsKey) {
  for (const char* name : {"pet_bottle", "snowman", "tokkuri"}) {
    Mesh mesh;
    for (auto& [n, m] : example_meshes())
      if (n == name) mesh = m;
    const auto p = segment_for_planning(mesh);
    for (RankBy rank_by : {RankBy::stability_index, RankBy::robust_index,
                           RankBy::required_grip_force, RankBy::epsilon}) {
      const std::string what = std::string(name) + " by " + std::string(to_string(rank_by));
      const PlanResult r = plan_uncached(p->context, figure_options(*p, rank_by));
      ASSERT_FALSE(r.grasps.empty()) << what;
      for (size_t i = 1; i < r.grasps.size(); ++i)
        EXPECT_GE(rank_key(r.grasps[i - 1], rank_by), rank_key(r.grasps[i], rank_by))
            << what << " rank " << i;
      for (const Grasp& g : r.grasps) EXPECT_LE(*g.robust_index, g.stability_index) << what;
    }
  }
}

TEST(PlannerRanking, RankedByRobustIndexTheTopNIsTheStartOfTheTopFiftyAndTheBestOfAll) {
  // robust_index is evaluated only as far down the index ranking as its bound needs: the
  // answer must still be the exact order of them all, whatever max_grasps.
  for (const char* name : {"pet_bottle", "snowman", "tokkuri", "hourglass"}) {
    Mesh mesh;
    for (auto& [n, m] : example_meshes())
      if (n == name) mesh = m;
    const auto p = segment_for_planning(mesh);
    PlanOptions options = figure_options(*p, RankBy::robust_index);
    options.max_grasps = 50;
    const PlanResult fifty = plan_uncached(p->context, options);
    ASSERT_FALSE(fifty.grasps.empty()) << name;
    for (size_t n : {1, 2, 5}) {
      options.max_grasps = n;
      expect_prefix(plan_uncached(p->context, options), fifty, n,
                    std::string(name) + " by robust_index");
    }
    // Every grasp the index ranking has (each with its robust figures) is no more robust
    // than the first of the robust ranking.
    PlanOptions by_index = figure_options(*p, RankBy::stability_index);
    by_index.max_grasps = 1000;
    for (const Grasp& g : plan_uncached(p->context, by_index).grasps)
      EXPECT_LE(*g.robust_index, *fifty.grasps[0].robust_index) << name << " rank " << g.rank;
  }
}

TEST(PlannerRanking, OnTheBottleOnATableRobustIndexTurnsTheWinnerFromTheWaistToTheBody) {
  // With 5 mm of pose error the waist's two-patch contact (0.0100) falls to one edge
  // patch (0.0038), while the cylindrical body keeps its 0.0076 along the axis.
  const auto p = segment_for_planning(make_pet_bottle());
  const double waist_z = pet_bottle_waist().z_m;
  const PlanResult by_index =
      plan_uncached(p->context, figure_options(*p, RankBy::stability_index));
  const PlanResult by_robust = plan_uncached(p->context, figure_options(*p, RankBy::robust_index));
  ASSERT_FALSE(by_index.grasps.empty());
  ASSERT_FALSE(by_robust.grasps.empty());
  const Grasp &waist = by_index.grasps[0], &body = by_robust.grasps[0];
  auto side = [](const Grasp& g) { return std::abs(g.X_OG.linear().col(2).z()) < 0.1; };
  EXPECT_TRUE(side(waist));
  EXPECT_NEAR(waist.X_OG.translation().z(), waist_z, 0.003);
  EXPECT_LT(*waist.robust_index, 0.5 * waist.stability_index);
  EXPECT_TRUE(side(body));
  EXPECT_GT(std::abs(body.X_OG.translation().z() - waist_z), 0.02);
  EXPECT_GT(*body.robust_index, 1.5 * *waist.robust_index);
  EXPECT_LT(body.stability_index, waist.stability_index);
}

TEST(PlannerRanking, TheSameRequestGivesIdenticalGraspsOnOneAndTwoWorkersRunAfterRun) {
  for (const char* name : {"pet_bottle", "snowman", "box"}) {
    Mesh mesh;
    for (auto& [n, m] : example_meshes())
      if (n == name) mesh = m;
    const auto p = segment_for_planning(mesh);
    for (RankBy rank_by : {RankBy::stability_index, RankBy::robust_index}) {
      const std::string what = std::string(name) + " by " + std::string(to_string(rank_by));
      PlanOptions options = figure_options(*p, rank_by);
      options.max_grasps = 20;
      auto run = [&](int workers) {
        ThreadPool pool(workers);
        return run_in_pool(pool, [&] { return plan_uncached(p->context, options, &pool); });
      };
      const PlanResult first = run(2), again = run(2), one = run(1);
      ASSERT_FALSE(first.grasps.empty()) << what;
      testing::expect_identical_plans(first, again, what + ", run after run");
      testing::expect_identical_plans(first, one, what + ", 2 workers against 1");
      expect_separated(first, options.min_separation, what);
    }
  }
}

}  // namespace
}  // namespace quadgrasp
