// The planner's one ranking (core/planner.h): the answer for N grasps is the start of
// the answer for more, on any number of workers; no grasp without force closure unless
// asked for; a grasp's source names what its pads hold at the returned pose.
#include <gtest/gtest.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>

#include "core/import/mesh_import.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/segmented_mesh.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

using Prepared = SegmentedMesh;
std::unique_ptr<Prepared> prepare(Mesh mesh) {
  return segment_for_planning(std::move(mesh));
}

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
    p = prepare(import_mesh(testing::read_file(path), options).mesh);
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
    const auto p = prepare(mesh);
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
    const auto p = prepare(mesh);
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
  const auto p = prepare(make_snowman(r1, r2, D));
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

}  // namespace
}  // namespace quadgrasp
