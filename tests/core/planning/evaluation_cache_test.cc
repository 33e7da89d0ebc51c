// The plan's evaluation cache (core/planning/evaluation_cache.h): a plan with the same
// gripper and another scene reuses the contact evaluations and answers exactly what a
// plan computing everything again answers; other pads share nothing, another hand with
// the same pads shares them; the cache stays within its bound.
#include "core/planning/evaluation_cache.h"

#include <gtest/gtest.h>

#include <map>
#include <set>
#include <string>
#include <thread>

#include "core/planning/collision_filter.h"
#include "core/planning/grasp_figures.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/identical_plans.h"
#include "tests/support/segmented_mesh.h"

namespace quadgrasp {
namespace {

const SegmentedMesh& segmented_bottle() {
  static const auto b = segment_for_planning(make_pet_bottle());
  return *b;
}

PlanOptions on_table(double height_m) {
  PlanOptions o;
  o.scene.obstacles.push_back(
      ObstaclePlane{Eigen::Vector3d(0, 0, height_m), Eigen::Vector3d::UnitZ()});
  o.figures.load = ObjectLoad{0.3, segmented_bottle().context.mass.p_OOcm, {0, 0, -9.81}};
  return o;
}

TEST(EvaluationCache, AnotherTableReusesTheContactsAndAnswersExactlyAsAFullPlan) {
  const SegmentedMesh& b = segmented_bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  ThreadPool pool(2);
  const PlanResult first = plan(context, on_table(0.0), &pool);
  const size_t filled = context.evaluations->bytes();
  ASSERT_GT(filled, 0u) << "the plan remembered no evaluation";
  // Higher tables: fewer grasps clear them, and every answer is the full plan's.
  for (double height : {0.01, 0.04, 0.08}) {
    const PlanResult again = plan(context, on_table(height), &pool);
    const PlanResult full = plan_uncached(context, on_table(height), &pool);
    testing::expect_identical_plans(again, full, "table at " + std::to_string(height) + " m");
  }
  // The same poses on the same surfaces: a higher table adds only backed-off poses.
  EXPECT_LT(context.evaluations->bytes(), 3 * filled);
  EXPECT_LE(context.evaluations->bytes(), 2 * EvaluationCache::kKindBytes);
  EXPECT_LE(context.evaluations->bytes(), plan_memo_bytes(context));
}

TEST(EvaluationCache, OtherPadsGetTheirOwnEvaluations) {
  const SegmentedMesh& b = segmented_bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  PlanOptions narrow = on_table(0.0);
  plan(context, narrow);
  narrow.gripper.pad_width = 0.015;  // other pads: other contacts at the same poses
  testing::expect_identical_plans(plan(context, narrow), plan_uncached(context, narrow),
                                  "narrower pads");
  narrow.gripper.closing_depth = 0.0015;
  testing::expect_identical_plans(plan(context, narrow), plan_uncached(context, narrow),
                                  "a shallower press");
  EXPECT_LE(context.evaluations->bytes(), 2 * EvaluationCache::kKindBytes);
}

// The faces' moments are kept for the mesh planned last (its next plan with new pads
// refits without computing them again: OtherPadsGetTheirOwnEvaluations checks those
// plans against full ones) and released when another mesh is planned.
TEST(EvaluationCache, TheMeshPlannedLastKeepsItsFaceMoments) {
  const SegmentedMesh& b = segmented_bottle();
  static const auto cylinder = segment_for_planning(make_cylinder(0.03, 0.1));
  PlanningContext bottle = make_planning_context(b.mesh, b.segmentation);
  PlanningContext other = make_planning_context(cylinder->mesh, cylinder->segmentation);
  PlanOptions options = on_table(0.0);
  plan_uncached(bottle, options);
  EXPECT_EQ(kept_face_moments(bottle), 0u) << "plan_uncached() keeps nothing";
  plan(bottle, options);
  const size_t kept = kept_face_moments(bottle);
  EXPECT_GT(kept, b.mesh.faces.size() / 2);  // the refits reach most of a bottle's faces
  EXPECT_LE(kept, b.mesh.faces.size());
  options.gripper.pad_width = 0.018;
  plan(bottle, options);
  EXPECT_GE(kept_face_moments(bottle), kept);
  PlanningContext copy = bottle;  // copies share them
  EXPECT_EQ(kept_face_moments(copy), kept_face_moments(bottle));
  EXPECT_EQ(kept_face_moments_bytes(), b.mesh.faces.size() * sizeof(FaceMoments::Figures));
  plan(other, PlanOptions{});
  EXPECT_EQ(kept_face_moments(bottle), 0u) << "another mesh planned: released";
  EXPECT_GT(kept_face_moments(other), 0u);
  EXPECT_EQ(kept_face_moments_bytes(), cylinder->mesh.faces.size() * sizeof(FaceMoments::Figures));
}

// Two meshes planned at once, each with new pads again and again: each plan takes the
// other's moments away (or finds its own kept) while that one may still be running on
// them. Every answer is the full plan's (under ThreadSanitizer too: scripts/sanitize.sh).
TEST(EvaluationCache, TwoMeshesPlannedAtOnceTakeTurnsKeepingTheirMoments) {
  static const auto cylinder = segment_for_planning(make_cylinder(0.03, 0.1));
  static const auto sphere = segment_for_planning(make_sphere(0.035));
  const SegmentedMesh* meshes[2] = {cylinder.get(), sphere.get()};
  const double widths[] = {0.022, 0.018, 0.02};
  std::vector<PlanResult> full[2], kept[2];
  for (int m = 0; m < 2; ++m) {
    const PlanningContext c = make_planning_context(meshes[m]->mesh, meshes[m]->segmentation);
    for (double w : widths) {
      PlanOptions o;
      o.gripper.pad_width = w;
      full[m].push_back(plan_uncached(c, o));
    }
  }
  const PlanningContext contexts[2] = {
      make_planning_context(meshes[0]->mesh, meshes[0]->segmentation),
      make_planning_context(meshes[1]->mesh, meshes[1]->segmentation)};
  std::thread threads[2];
  for (int m = 0; m < 2; ++m)
    threads[m] = std::thread([&, m] {
      const PlanningContext& c = contexts[m];
      for (double w : widths) {
        PlanOptions o;
        o.gripper.pad_width = w;
        kept[m].push_back(plan(c, o));
      }
    });
  for (std::thread& t : threads) t.join();
  for (int m = 0; m < 2; ++m)
    for (size_t k = 0; k < full[m].size(); ++k)
      testing::expect_identical_plans(kept[m][k], full[m][k],
                                      "mesh " + std::to_string(m) + ", plan " + std::to_string(k));
}

// A fleet with three hands asks in turn: each hand's plans are remembered beside the
// others', so the fourth request (the first hand again) computes nothing new.
TEST(EvaluationCache, HandsAskingInTurnKeepTheirEvaluations) {
  const SegmentedMesh& b = segmented_bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  ThreadPool pool(2);
  std::vector<PlanOptions> hands(3, on_table(0.0));
  hands[1].gripper.pad_width = 0.018;
  hands[2].gripper.pad_length = 0.03, hands[2].gripper.finger_length = 0.05;
  for (const PlanOptions& hand : hands) plan(context, hand, &pool);
  const size_t filled = context.evaluations->bytes();
  for (int turn = 0; turn < 2; ++turn)
    for (size_t h = 0; h < hands.size(); ++h) {
      PlanOptions again = hands[h];  // another table: the plan memo does not answer it
      std::get<ObstaclePlane>(again.scene.obstacles[0]).point_W.z() = 0.001 * (turn + 1);
      testing::expect_identical_plans(plan(context, again, &pool),
                                      plan_uncached(context, again, &pool),
                                      "hand " + std::to_string(h) + " again");
    }
  // The same poses at another table height: at most the backed-off ones are new.
  EXPECT_LT(context.evaluations->bytes(), filled + filled / 4);
  EXPECT_LE(context.evaluations->bytes(), 2 * EvaluationCache::kKindBytes);
}

// Many pads, one after another: the 8 most recent are kept, within the bound of their
// kind; an older one is computed again.
TEST(EvaluationCache, TheMostRecentPadsAreKeptWithinTheBound) {
  const SegmentedMesh& b = segmented_bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  ThreadPool pool(2);
  PlanOptions o = on_table(0.0);
  auto with_pads = [&](int k, double mass_kg) {
    o.gripper.pad_width = 0.016 + 0.001 * k;
    o.figures.load->mass_kg = mass_kg;  // another load: the plan memo does not answer
    plan(context, o, &pool);
    return context.evaluations->bytes();
  };
  size_t most = 0;
  for (int k = 0; k < 12; ++k) most = std::max(most, with_pads(k, 0.3));
  EXPECT_LE(most, 2 * EvaluationCache::kKindBytes);
  const size_t kept = context.evaluations->bytes();
  for (int k = 12 - int(EvaluationCache::kTables); k < 12; ++k)
    EXPECT_EQ(with_pads(k, 0.4), kept) << "pads " << k << " were computed again";
  EXPECT_NE(with_pads(0, 0.4), kept) << "the oldest pads were kept beyond the bound";
}

TEST(EvaluationCache, EvaluateGraspReadsNoGripperFieldButThePadsAndTheFriction) {
  // The cache's key leaves every other field out: each one changed (a new field too,
  // through the field table) must leave every evaluation bit for bit as it was.
  const SegmentedMesh& b = segmented_bottle();
  const GripperParams base;
  const CandidateSet set = generate_candidates(b.mesh, b.segmentation, base);
  ASSERT_GE(set.candidates.size(), 20u);
  const std::set<std::string> pads = {"max_opening", "min_opening",   "pad_width",
                                      "pad_length",  "closing_depth", "friction"};
  for (const GripperField& f : gripper_fields()) {
    if (pads.count(f.name)) continue;
    GripperParams other = base;
    double* v = f.values(other);
    for (int i = 0; i < f.count(); ++i) v[i] = f.is_optional() ? 10.0 : v[i] * 1.25;
    const FaceMoments moments(b.mesh, b.context.refit);
    for (size_t c = 0; c < set.candidates.size(); c += 5) {
      const GraspSurfaces s =
          surfaces_for(b.context, set.candidates[c].source, ContactModelKind::quadric, &moments);
      const GraspEvaluation e0 = evaluate_grasp(set.candidates[c].X_OG, s, base);
      const GraspEvaluation e1 = evaluate_grasp(set.candidates[c].X_OG, s, other);
      EXPECT_EQ(e0.reject, e1.reject) << f.name;
      EXPECT_EQ(e0.stability_index, e1.stability_index) << f.name;
      EXPECT_EQ(e0.X_OG.matrix(), e1.X_OG.matrix()) << f.name;
      EXPECT_EQ(e0.contacts[0].e_n, e1.contacts[0].e_n) << f.name;
    }
  }
}

TEST(EvaluationCache, AHandWithOtherFingersPalmOrFrictionSharesThePadsEvaluations) {
  const SegmentedMesh& b = segmented_bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  PlanOptions o = on_table(0.0);
  plan(context, o);
  const size_t filled = context.evaluations->bytes();
  o.gripper.friction = 0.7;
  o.gripper.palm_size = {0.07, 0.05, 0.04};
  o.gripper.finger_length = 0.07;
  o.gripper.clearance = 0.003;
  testing::expect_identical_plans(plan(context, o), plan_uncached(context, o),
                                  "another hand, the same pads");
  // Other collisions back other seeds off: a few new poses, not a second table.
  EXPECT_LT(context.evaluations->bytes(), filled + filled / 2);
}

TEST(EvaluationCache, TheCollisionCheckIsItsObstacleHalfThenItsObjectHalf) {
  // The cache remembers only the object's half: the two halves must be the whole check,
  // over poses that hit the table, the object, both and neither.
  const SegmentedMesh& b = segmented_bottle();
  const GripperParams g;
  const CandidateSet set = generate_candidates(b.mesh, b.segmentation, g);
  std::map<RejectReason, int> seen;
  const FaceMoments moments(b.mesh, b.context.refit);
  for (double height : {0.0, 0.05}) {
    const PlanOptions o = on_table(height);
    const auto scene = make_scene_collision_model(o.scene);
    for (const auto& c : set.candidates) {
      const GraspEvaluation e = evaluate_grasp(
          c.X_OG, surfaces_for(b.context, c.source, ContactModelKind::quadric, &moments), g);
      if (e.reject != RejectReason::none) continue;
      const auto& object = *b.context.collision;
      const auto& bvh = b.context.mesh_surface.bvh;
      const RejectReason whole =
          check_collisions(object, bvh, scene.get(), o.scene.object_pose(), e.X_OG, e.width_m, g);
      const RejectReason halves =
          meets_obstacle(scene.get(), o.scene.object_pose(), e.X_OG, e.width_m, g)
              ? RejectReason::obstacle
              : (meets_object(object, bvh, e.X_OG, e.width_m, g) ? RejectReason::collision
                                                                 : RejectReason::none);
      EXPECT_EQ(whole, halves);
      ++seen[whole];
    }
  }
  EXPECT_GT(seen[RejectReason::none], 0);
  EXPECT_GT(seen[RejectReason::collision], 0);
  EXPECT_GT(seen[RejectReason::obstacle], 0);
}

// Every field of two evaluations, bit for bit (EXPECT_EQ on doubles is exact).
void expect_same(const GraspEvaluation& a, const GraspEvaluation& b) {
  EXPECT_EQ(a.reject, b.reject);
  EXPECT_EQ(a.X_OG.matrix(), b.X_OG.matrix());
  EXPECT_EQ(a.width_m, b.width_m);
  EXPECT_EQ(a.stability_index, b.stability_index);
  for (int k = 0; k < 2; ++k) {
    const PadContact &x = a.contacts[k], &y = b.contacts[k];
    EXPECT_EQ(x.touched, y.touched) << "pad " << k;
    EXPECT_EQ(x.first_touch_m, y.first_touch_m) << "pad " << k;
    EXPECT_EQ(x.force_integral_m3, y.force_integral_m3) << "pad " << k;
    EXPECT_EQ(x.e_n, y.e_n) << "pad " << k;
    EXPECT_EQ(x.area, y.area) << "pad " << k;
    EXPECT_EQ(x.regions, y.regions) << "pad " << k;
    EXPECT_EQ(x.condition, y.condition) << "pad " << k;
    EXPECT_EQ(x.stress_model, y.stress_model) << "pad " << k;
    EXPECT_EQ(x.p_OC, y.p_OC) << "pad " << k;
    EXPECT_EQ(x.cop_y_m, y.cop_y_m) << "pad " << k;
    EXPECT_EQ(x.cop_z_m, y.cop_z_m) << "pad " << k;
    EXPECT_EQ(x.n_O, y.n_O) << "pad " << k;
  }
}

TEST(EvaluationCache, RemembersWhatItComputed) {
  const SegmentedMesh& b = segmented_bottle();
  EvaluationCache cache;
  GraspSurfaces s;
  s.mesh = &b.mesh;
  s.mesh_surface = &b.context.mesh_surface;
  const FaceMoments moments(b.mesh, b.context.refit);
  s.face_moments = &moments;
  // A side grasp on the waist.
  const Eigen::Isometry3d X = grasp_pose({0, 0, 0.085}, {-1, 0, 0}, {0, 1, 0});
  const GraspEvaluation direct = evaluate_grasp(X, s, GripperParams{});
  ASSERT_EQ(direct.reject, RejectReason::none);
  const GraspEvaluation computed = cache.evaluate(X, s, -1, GripperParams{});
  const size_t after_one = cache.bytes();
  const GraspEvaluation remembered = cache.evaluate(X, s, -1, GripperParams{});
  EXPECT_EQ(cache.bytes(), after_one) << "a second evaluation of the pose was stored again";
  expect_same(computed, direct);
  expect_same(remembered, direct);
  // Another sampling or model is another evaluation.
  cache.evaluate(X, s, -1, GripperParams{}, PadSampling{6, 64});
  EXPECT_GT(cache.bytes(), after_one);
  // A rejection is remembered whole too: a pose 1 m off the bottle touches nothing.
  const Eigen::Isometry3d away = grasp_pose({1, 0, 0.085}, {-1, 0, 0}, {0, 1, 0});
  const GraspEvaluation missed = evaluate_grasp(away, s, GripperParams{});
  ASSERT_EQ(missed.reject, RejectReason::no_contact);
  cache.evaluate(away, s, -1, GripperParams{});
  expect_same(cache.evaluate(away, s, -1, GripperParams{}), missed);
  // Another friction: the same contacts, the index of that friction.
  GripperParams rougher;
  rougher.friction = 0.8;
  expect_same(cache.evaluate(X, s, -1, rougher), evaluate_grasp(X, s, rougher));
}

// A pose and its half turn about the closing axis (the gripper approaching from the
// other side) put the pads on the same rectangles: evaluate_grasp() gives them one
// evaluation, turned, and the cache keeps one entry for both. Checked against pressing
// each pose's pads directly (press_pad, which knows nothing of the half turn).
TEST(EvaluationCache, APoseAndItsHalfTurnShareOneEvaluation) {
  const SegmentedMesh& b = segmented_bottle();
  GraspSurfaces s;
  s.mesh = &b.mesh;
  s.mesh_surface = &b.context.mesh_surface;
  s.model = ContactModelKind::mesh;
  const GripperParams g;
  // On the waist from −x (not canonical: the approach's first coordinate is negative),
  // turned 10° about the closing axis so that neither pad's grid lines up with the mesh.
  const Eigen::Isometry3d X = grasp_pose({0, 0, 0.085}, {-1, 0, 0}, {0, 1, 0}) *
                              Eigen::AngleAxisd(10 * M_PI / 180, Eigen::Vector3d::UnitX());
  ASSERT_FALSE(is_canonical_grasp_pose(X));
  const Eigen::Isometry3d H = half_turned(X);
  ASSERT_TRUE(is_canonical_grasp_pose(H));
  const GraspEvaluation x = evaluate_grasp(X, s, g), h = evaluate_grasp(H, s, g);
  ASSERT_EQ(h.reject, RejectReason::none);
  expect_same(x, half_turned(h));
  EXPECT_EQ(x.X_OG.linear(), X.linear()) << "the pose asked for keeps its rotation";
  for (int i = 0; i < 2; ++i) {
    const int k = i == 0 ? 1 : -1;
    const PadContact own = press_pad(b.context.mesh_surface, open_pad_frame(X, k, g.max_opening),
                                     g.pad_width, g.pad_length, g.closing_depth);
    EXPECT_NEAR(own.e_n, x.contacts[i].e_n, 1e-9 * own.e_n) << "pad " << k;
    EXPECT_NEAR(own.area, x.contacts[i].area, 1e-9 * own.area) << "pad " << k;
    EXPECT_NEAR(own.cop_y_m, x.contacts[i].cop_y_m, 1e-9) << "pad " << k;
    EXPECT_NEAR(own.cop_z_m, x.contacts[i].cop_z_m, 1e-9) << "pad " << k;
    EXPECT_LT((own.p_OC - x.contacts[i].p_OC).norm(), 1e-9) << "pad " << k;
  }
  // Exactly one of a pose and its half turn is canonical, whichever way it approaches
  // (axis-aligned ones included); one that approaches along no direction is its own.
  for (const Eigen::Vector3d& approach :
       {Eigen::Vector3d(0, 0, -1), Eigen::Vector3d(0, -1, 0), Eigen::Vector3d(0.6, -0.8, 0),
        Eigen::Vector3d(-1e-300, 0, 1)}) {
    Eigen::Isometry3d P = Eigen::Isometry3d::Identity();
    P.linear().col(2) = approach;
    EXPECT_NE(is_canonical_grasp_pose(P), is_canonical_grasp_pose(half_turned(P)))
        << approach.transpose();
  }
  Eigen::Isometry3d nowhere = Eigen::Isometry3d::Identity();
  nowhere.linear().col(2).setConstant(std::nan(""));
  EXPECT_TRUE(is_canonical_grasp_pose(nowhere) && is_canonical_grasp_pose(half_turned(nowhere)));
  EvaluationCache cache;
  expect_same(cache.evaluate(H, s, -1, g), h);
  const size_t one = cache.bytes();
  expect_same(cache.evaluate(X, s, -1, g), x);
  EXPECT_EQ(cache.bytes(), one) << "the half turn was stored again";
}

// The cache keeps each remembered contact evaluation in far less than a GraspEvaluation,
// and a collision in a few words.
TEST(EvaluationCache, EntriesAreCompact) {
  EXPECT_LE(sizeof(EvaluationCache::StoredEvaluation), 256u);
  EXPECT_LT(sizeof(EvaluationCache::StoredEvaluation), sizeof(GraspEvaluation) * 2 / 3);
  const SegmentedMesh& b = segmented_bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  const PlanResult r = plan(context, on_table(0.0), nullptr);
  ASSERT_FALSE(r.grasps.empty());
  // A plan on the 19k-face bottle with a table remembers ~550 contacts (~290 B each) and
  // ~300 collisions (~50 B): ~170 KB, where whole evaluations under their bytes as keys
  // took ~0.5 MB.
  EXPECT_LT(context.evaluations->bytes(), 256u * 1024) << r.stats.refined << " refined";
}

}  // namespace
}  // namespace quadgrasp
