// Segmentation benchmarks (DESIGN §5: 10k faces ≤ 0.4 s first bar, ≤ 0.1 s target;
// 100k faces ≤ 5 s; cost ~ n log n). Meshes are the project's pet bottle at several
// resolutions, so the figures need nothing outside the repository.
//   build/bin/segmentation_bench --benchmark_filter=Segment
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <optional>
#include <string>

#include "core/common/thread_pool.h"
#include "core/geometry/quadric_fit.h"
#include "core/segmentation/face_clustering.h"
#include "core/segmentation/segmentation.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

// Resolution of make_pet_bottle for about n faces (19k at resolution 1).
Mesh bottle_with_faces(int n) {
  return make_pet_bottle(n / 19008.0);
}

QuadricMoments sphere_patch_moments() {
  const Mesh sphere = make_sphere(0.04, 0.1);
  const NormalizedFrame frame = normalized_frame(sphere);
  QuadricMoments m;
  for (const auto& f : sphere.faces)
    m += triangle_moments(frame.to_normalized(sphere.vertices[f[0]]),
                          frame.to_normalized(sphere.vertices[f[1]]),
                          frame.to_normalized(sphere.vertices[f[2]]));
  return m;
}

void BM_QuadricFitErrorOnly(benchmark::State& state) {
  const QuadricMoments m = sphere_patch_moments();
  for (auto _ : state) benchmark::DoNotOptimize(quadric_fit_error_sq(m));
}
BENCHMARK(BM_QuadricFitErrorOnly);

void BM_QuadricFitWithCoefficients(benchmark::State& state) {
  const QuadricMoments m = sphere_patch_moments();
  for (auto _ : state) benchmark::DoNotOptimize(fit_quadric(m));
}
BENCHMARK(BM_QuadricFitWithCoefficients);

void BM_MergeCost(benchmark::State& state) {
  const QuadricMoments m = sphere_patch_moments();
  const ClusteringOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(merge_error_m(m, 200, m, 300, options, 0.05));
}
BENCHMARK(BM_MergeCost);

// Args: faces, workers (1: no pool, as before; 2: the faces' moments and first fits
// spread over a pool of 2, as the server runs it).
void BM_Segment(benchmark::State& state) {
  const Mesh mesh = bottle_with_faces(int(state.range(0)));
  const int workers = int(state.range(1));
  std::optional<ThreadPool> pool;
  if (workers > 1) pool.emplace(workers);
  size_t fits = 0;
  for (auto _ : state) {
    const Segmentation s =
        pool ? run_in_pool(*pool, [&] { return segment(mesh, SegmentationOptions{}, {}, &*pool); })
             : segment(mesh, SegmentationOptions{});
    fits = s.fits;
    benchmark::DoNotOptimize(s.levels.data());
  }
  const double faces = double(mesh.faces.size());
  state.counters["faces"] = faces;
  state.counters["fits_per_face"] = double(fits) / faces;
  state.counters["us_per_face"] = benchmark::Counter(
      faces * 1e-6, benchmark::Counter::kIsIterationInvariantRate | benchmark::Counter::kInvert);
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  // Peak resident size of the whole process (mesh, benchmark harness and all) per face.
  state.counters["peak_rss_bytes_per_face"] = double(usage.ru_maxrss) * 1024.0 / faces;
  state.SetLabel(std::to_string(workers) + " workers");
}
BENCHMARK(BM_Segment)
    ->ArgsProduct({{10000, 19000, 30000, 67000, 100000}, {1, 2}})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadgrasp

BENCHMARK_MAIN();
