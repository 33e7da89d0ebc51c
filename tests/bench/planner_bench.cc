// Planning benchmarks (DESIGN §5): score one grasp (≤ 0.2 ms, target 20 µs), plan on an
// already segmented ~19k-face bottle including the collision filter (≤ 50 ms, target
// 5 ms), one worker against two (the plan runs as a pool job, so "1 worker" is one
// thread in all), with and without a table.
//   build/bin/planner_bench
#include <benchmark/benchmark.h>

#include <ctime>

#include "core/import/mesh_import.h"
#include "core/planning/collision_filter.h"
#include "core/planning/planner.h"
#include "core/shapes/mesh_generators.h"
#include "tests/support/test_meshes.h"

namespace quadgrasp {
namespace {

struct Bottle {
  Mesh mesh = make_pet_bottle();
  Segmentation segmentation = segment(mesh, SegmentationOptions{});
  PlanningContext context = make_planning_context(mesh, segmentation);
};
const Bottle& bottle() {
  static const Bottle b;
  return b;
}

Scene table() {
  Scene s;
  s.obstacles.push_back(ObstaclePlane{Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitZ()});
  return s;
}

// A side grasp on the waist, as a robot would send it to /v1/score.
const Eigen::Isometry3d kWaistGrasp = grasp_pose({0, 0, 0.085}, {-1, 0, 0}, {0, 1, 0});

void BM_ScoreOneGrasp(benchmark::State& state) {
  const auto model = state.range(0) == 0 ? ContactModelKind::quadric : ContactModelKind::mesh;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        score(bottle().context, kWaistGrasp, std::nullopt, GripperParams{}, model));
  state.SetLabel(std::string(to_string(model)));
}
BENCHMARK(BM_ScoreOneGrasp)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_ContactOnly(benchmark::State& state) {
  // evaluate_grasp without collision or epsilon: the pads' contact mechanics alone.
  const auto& b = bottle();
  GraspSurfaces s;
  s.mesh = &b.mesh;
  s.mesh_surface = &b.context.mesh_surface;
  const FaceMoments moments(b.mesh, b.context.refit);
  s.face_moments = &moments;
  s.model = state.range(0) == 0 ? ContactModelKind::quadric : ContactModelKind::mesh;
  for (auto _ : state) benchmark::DoNotOptimize(evaluate_grasp(kWaistGrasp, s, GripperParams{}));
  state.SetLabel(std::string(to_string(s.model)));
}
BENCHMARK(BM_ContactOnly)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_CollisionFilterPerCandidate(benchmark::State& state) {
  const auto& b = bottle();
  const Scene scene = state.range(0) ? table() : Scene{};
  const auto obstacles = make_scene_collision_model(scene);
  const Eigen::Isometry3d X_OG = grasp_pose({0, 0, 0.085}, {-1, 0, 0}, {0, 1, 0});
  for (auto _ : state)
    benchmark::DoNotOptimize(check_collisions(*b.context.collision, b.context.mesh_surface.bvh,
                                              obstacles.get(), scene.object_pose(), X_OG, 0.0608,
                                              GripperParams{}));
  state.SetLabel(state.range(0) ? "with table" : "no obstacle");
}
BENCHMARK(BM_CollisionFilterPerCandidate)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_PlanSegmentedBottle(benchmark::State& state) {
  const auto& b = bottle();
  ThreadPool pool(int(state.range(0)));
  PlanOptions options;
  if (state.range(1)) options.scene = table();
  if (!state.range(2)) options.figures.pose_tolerance.reset();
  size_t candidates = 0, refined = 0;
  const std::clock_t cpu_start = std::clock();  // all threads: the plan's cost whatever the load
  for (auto _ : state) {
    const PlanResult r =
        run_in_pool(pool, [&] { return plan_uncached(b.context, options, &pool); });
    candidates = r.stats.candidates, refined = r.stats.refined;
    benchmark::DoNotOptimize(r.grasps.data());
  }
  state.counters["candidates"] = double(candidates);
  state.counters["refined"] = double(refined);
  state.counters["cpu_ms"] =
      1e3 * double(std::clock() - cpu_start) / CLOCKS_PER_SEC / double(state.iterations());
  state.SetLabel(std::to_string(state.range(0)) + " workers" + (state.range(1) ? ", table" : "") +
                 (state.range(2) ? "" : ", no robust figures"));
}
// Arguments: workers, table, robust figures (the default pose tolerance) or none.
BENCHMARK(BM_PlanSegmentedBottle)
    ->Args({1, 0, 1})
    ->Args({2, 0, 1})
    ->Args({2, 0, 0})
    ->Args({1, 1, 1})
    ->Args({2, 1, 1})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// What a fleet sends: plan() with the memo and the evaluation cache in force, every
// request a question not asked before. Argument 0: workers; 1: what changes from one
// request to the next:
//   0  the table's height: the contacts come from the evaluation cache, the collision
//      checks and figures are computed;
//   1  the gripper's friction (a hand with other pad material): the same, the index
//      rescaled;
//   2  the pads' width: nothing is shared, a whole plan plus filling the cache (a tenth
//      of a micrometre more each request: the faces under a pad hardly change, so a
//      cache keyed by anything coarser than the exact numbers, such as a refit's face
//      list, would serve most of the plan from the requests before (84 % of the refits'
//      face lists repeat across requests, 3 % within one) and say nothing of a fleet
//      whose grippers differ by millimetres);
//   3  the fingers' length (another hand with the same pads): the contacts from the
//      cache, every collision check computed;
//   4  three hands with pads of their own asking in turn, each on a new table height:
//      each hand's contacts and collisions from the cache.
void BM_PlanNewQuestion(benchmark::State& state) {
  const auto& b = bottle();
  PlanningContext context = make_planning_context(b.mesh, b.segmentation);
  ThreadPool pool(int(state.range(0)));
  const long change = state.range(1);
  PlanOptions options;
  options.scene = table();
  run_in_pool(pool, [&] { return plan(context, options, &pool); });  // the first request
  long i = 0;
  const std::clock_t cpu_start = std::clock();
  for (auto _ : state) {
    ++i;
    if (change == 0)
      std::get<ObstaclePlane>(options.scene.obstacles[0]).point_W.z() = -1e-5 * double(i % 2000);
    else if (change == 1)
      options.gripper.friction = 0.5 + 1e-6 * double(i);
    else if (change == 2)
      options.gripper.pad_width = 0.022 + 1e-7 * double(i);
    else if (change == 3)
      options.gripper.finger_length = 0.06 + 1e-7 * double(i);
    else {
      options.gripper.pad_width = 0.018 + 0.002 * double(i % 3);
      std::get<ObstaclePlane>(options.scene.obstacles[0]).point_W.z() = -1e-5 * double(i % 2000);
    }
    const PlanResult r = run_in_pool(pool, [&] { return plan(context, options, &pool); });
    benchmark::DoNotOptimize(r.grasps.data());
  }
  state.counters["cpu_ms"] =
      1e3 * double(std::clock() - cpu_start) / CLOCKS_PER_SEC / double(state.iterations());
  state.counters["cache_KiB"] = double(plan_memo_bytes(context)) / 1024;
  const char* what[] = {"table height", "friction", "pad width", "finger length",
                        "table height for one of three hands"};
  state.SetLabel(std::to_string(state.range(0)) + " workers, a new " + what[change] +
                 " each request");
}
BENCHMARK(BM_PlanNewQuestion)
    ->ArgsProduct({{1, 2}, {0, 1, 2, 3, 4}})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

// A real scan (../shared/meshes/real, skipped without it): a 16k-face YCB bottle
// with many more surviving candidates than the generated bottle.
struct Scan {
  Mesh mesh;
  Segmentation segmentation;
  PlanningContext context;
};
const Scan* scan() {
  static const std::unique_ptr<Scan> s = []() -> std::unique_ptr<Scan> {
    const auto shared = testing::shared_dir();
    if (!shared) return nullptr;
    const std::string path = *shared + "/meshes/real/ycb_windex_spray_bottle.ply";
    ImportOptions options;
    options.format = MeshFormat::ply;
    auto out = std::make_unique<Scan>();
    out->mesh = import_mesh(testing::read_file(path), options).mesh;
    out->segmentation = segment(out->mesh, SegmentationOptions{});
    out->context = make_planning_context(out->mesh, out->segmentation);
    return out;
  }();
  return s.get();
}

void BM_PlanSegmentedScan(benchmark::State& state) {
  const Scan* s = scan();
  if (!s) {
    state.SkipWithError("../shared is absent");
    return;
  }
  ThreadPool pool(int(state.range(0)));
  PlanOptions options;
  if (!state.range(1)) options.figures.pose_tolerance.reset();
  size_t candidates = 0, refined = 0;
  const std::clock_t cpu_start = std::clock();  // all threads: the plan's cost whatever the load
  for (auto _ : state) {
    const PlanResult r =
        run_in_pool(pool, [&] { return plan_uncached(s->context, options, &pool); });
    candidates = r.stats.candidates, refined = r.stats.refined;
    benchmark::DoNotOptimize(r.grasps.data());
  }
  state.counters["candidates"] = double(candidates);
  state.counters["refined"] = double(refined);
  state.counters["cpu_ms"] =
      1e3 * double(std::clock() - cpu_start) / CLOCKS_PER_SEC / double(state.iterations());
  state.SetLabel("ycb_windex_spray_bottle, " + std::to_string(state.range(0)) + " workers" +
                 (state.range(1) ? "" : ", no robust figures"));
}
// Arguments: workers, robust figures (the default pose tolerance) or none.
BENCHMARK(BM_PlanSegmentedScan)
    ->Args({1, 1})
    ->Args({2, 1})
    ->Args({2, 0})
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

void BM_PlanningContext(benchmark::State& state) {
  const auto& b = bottle();
  for (auto _ : state) benchmark::DoNotOptimize(make_planning_context(b.mesh, b.segmentation));
}
BENCHMARK(BM_PlanningContext)->Unit(benchmark::kMillisecond);

void BM_PlanRepeated(benchmark::State& state) {
  // The same plan asked again: answered from the context's memo.
  const auto& b = bottle();
  PlanOptions options;
  plan(b.context, options);
  for (auto _ : state) benchmark::DoNotOptimize(plan(b.context, options).grasps.data());
}
BENCHMARK(BM_PlanRepeated)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace quadgrasp

BENCHMARK_MAIN();
