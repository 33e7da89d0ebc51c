// Contact mechanics benchmarks (DESIGN §5: scoring one grasp, i.e. pressing two pads
// with the quadric model, ≤ 0.2 ms first bar, ≤ 20 µs target). The mesh model and the
// BVH build are here too: the mesh model is the reference, not the hot path.
//   build/bin/contact_bench
#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>

#include "core/geometry/ray_surfaces.h"
#include "core/geometry/triangle_bvh.h"
#include "core/mechanics/contact_model.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

constexpr double kW = 0.022, kL = 0.038, kDepth = 0.002;  // DESIGN §3 defaults

// Pad k = +1 at +x closing along −x, k = −1 at −x closing along +x, both with their
// length along z, centred at height z (the two fingers of a parallel gripper).
Eigen::Isometry3d pad(int k, double z, double open_half_width = 0.0425) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear().col(0) = Eigen::Vector3d(-k, 0, 0);
  X.linear().col(1) = Eigen::Vector3d(0, -k, 0);
  X.linear().col(2) = Eigen::Vector3d::UnitZ();
  X.translation() = Eigen::Vector3d(k * open_half_width, 0, z);
  return X;
}

QuadricRaySurface sphere_surface(double R) {
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[0] = f[1] = f[2] = 1 / (R * R);
  f[9] = -1;
  QuadricRaySurface s;
  s.pieces.push_back({f, std::nullopt, std::nullopt});
  return s;
}

// The shared hourglass's waist (a = 20 mm, c = 30 mm) as segment() would give it: a
// box around the cluster, so every hit is checked against it.
QuadricRaySurface waist_surface() {
  QuadricCoefficients f = QuadricCoefficients::Zero();
  f[0] = f[1] = 1 / (0.02 * 0.02);
  f[2] = -1 / (0.03 * 0.03);
  f[9] = -1;
  CanonicalForm form;
  form.extent_min = Eigen::Vector3d(-0.039, -0.039, -0.05);
  form.extent_max = Eigen::Vector3d(0.039, 0.039, 0.05);
  QuadricRaySurface s;
  s.pieces.push_back({f, canonical_box(form, 0.002), std::nullopt});
  return s;
}

template <class Surface>
void press_two_pads(benchmark::State& state, const Surface& surface, double z) {
  double e_n = 0;
  for (auto _ : state) {
    const PadContact a = press_pad(surface, pad(+1, z), kW, kL, kDepth);
    const PadContact b = press_pad(surface, pad(-1, z), kW, kL, kDepth);
    e_n = a.e_n + b.e_n;
    benchmark::DoNotOptimize(e_n);
  }
  state.counters["e_n_sum_mm"] = e_n * 1e3;
}

void BM_TwoPadsQuadricSphere(benchmark::State& state) {
  press_two_pads(state, sphere_surface(0.04), 0.0);
}
BENCHMARK(BM_TwoPadsQuadricSphere);

void BM_TwoPadsQuadricHyperboloidWaist(benchmark::State& state) {
  press_two_pads(state, waist_surface(), 0.0);
}
BENCHMARK(BM_TwoPadsQuadricHyperboloidWaist);

// Finer sampling, for the cost of accuracy beyond the default's ~0.3 %.
void BM_TwoPadsQuadricWaistFine(benchmark::State& state) {
  const QuadricRaySurface s = waist_surface();
  const PadSampling fine{24, 1024};
  for (auto _ : state) {
    benchmark::DoNotOptimize(press_pad(s, pad(+1, 0), kW, kL, kDepth, fine).e_n);
    benchmark::DoNotOptimize(press_pad(s, pad(-1, 0), kW, kL, kDepth, fine).e_n);
  }
}
BENCHMARK(BM_TwoPadsQuadricWaistFine);

// The pet bottle's grip waist (z = 85 mm) with the mesh model.
void BM_TwoPadsMeshPetBottle(benchmark::State& state) {
  const Mesh mesh = make_pet_bottle(state.range(0) / 19008.0);
  const MeshRaySurface surface = make_mesh_ray_surface(mesh);
  state.counters["faces"] = static_cast<double>(mesh.faces.size());
  press_two_pads(state, surface, pet_bottle_waist().z_m);
}
BENCHMARK(BM_TwoPadsMeshPetBottle)->Arg(10000)->Arg(19008)->Unit(benchmark::kMicrosecond);

void BM_BvhBuildPetBottle(benchmark::State& state) {
  const Mesh mesh = make_pet_bottle(state.range(0) / 19008.0);
  state.counters["faces"] = static_cast<double>(mesh.faces.size());
  for (auto _ : state) benchmark::DoNotOptimize(build_triangle_bvh(mesh).nodes.size());
}
BENCHMARK(BM_BvhBuildPetBottle)->Arg(10000)->Arg(19008)->Arg(100000)->Unit(benchmark::kMillisecond);

void BM_MeshRayPetBottle(benchmark::State& state) {
  const MeshRaySurface surface = make_mesh_ray_surface(make_pet_bottle(1.0));
  double y = 0;
  for (auto _ : state) {
    y = y > 0.01 ? -0.01 : y + 1e-4;
    benchmark::DoNotOptimize(ray_entry(surface, {-0.1, y, 0.085}, Eigen::Vector3d::UnitX()));
  }
}
BENCHMARK(BM_MeshRayPetBottle);

}  // namespace
}  // namespace quadgrasp

BENCHMARK_MAIN();
