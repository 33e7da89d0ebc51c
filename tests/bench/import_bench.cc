// The canonical form (mesh_canonical.h) on a ~100k-face bottle: welding, orientation,
// sorting and hashing, from a triangle soup as the import worker sends it (three
// corners per face, as STL holds them) and from an indexed mesh, outward and inside out.
// And a whole import (binary STL, OBJ, ASCII PLY) through a pool of workers started
// ahead, as the server imports (its parts as counters, in ms).
#include <benchmark/benchmark.h>

#include "core/import/import_worker_pool.h"
#include "core/import/mesh_canonical.h"
#include "core/import/mesh_import.h"
#include "core/shapes/mesh_generators.h"

namespace quadgrasp {
namespace {

Mesh bottle(int faces) {
  return make_pet_bottle(faces / 19008.0);
}  // as segmentation_bench

struct Input {
  std::vector<Eigen::Vector3d> vertices;
  std::vector<Face> faces;
};

Input soup(const Mesh& m, bool inside_out) {
  Input in;
  for (const Face& f : m.faces) {
    const auto i = static_cast<int32_t>(in.vertices.size());
    for (int k : {0, inside_out ? 2 : 1, inside_out ? 1 : 2})
      in.vertices.push_back(m.vertices[f[k]]);
    in.faces.push_back({i, i + 1, i + 2});
  }
  return in;
}

Input indexed(const Mesh& m, bool inside_out) {
  Input in{m.vertices, m.faces};
  if (inside_out)
    for (Face& f : in.faces) std::swap(f[1], f[2]);
  return in;
}

void run(benchmark::State& state, const Input& in) {
  size_t reoriented = 0;
  for (auto _ : state) {
    const ImportedMesh m = canonical_mesh(in.vertices, in.faces, LengthUnit::m, ImportLimits{});
    reoriented = m.info.faces_reoriented;
    benchmark::DoNotOptimize(m.mesh.faces.data());
  }
  state.counters["faces"] = double(in.faces.size());
  state.counters["faces_reoriented"] = double(reoriented);
}

void BM_CanonicalSoup(benchmark::State& state) {
  run(state, soup(bottle(int(state.range(0))), state.range(1) != 0));
}
void BM_CanonicalIndexed(benchmark::State& state) {
  run(state, indexed(bottle(int(state.range(0))), state.range(1) != 0));
}
BENCHMARK(BM_CanonicalSoup)->Args({100000, 0})->Args({100000, 1})->Unit(benchmark::kMillisecond);
BENCHMARK(BM_CanonicalIndexed)->Args({100000, 0})->Args({100000, 1})->Unit(benchmark::kMillisecond);

// import_mesh() of the bottle as a file of the format (0: binary STL, 1: OBJ, 2: ASCII
// PLY), each import a pooled worker (the pool of 2 refills beside the next import, as in
// the server).
void BM_ImportPooled(benchmark::State& state) {
  const Mesh mesh = bottle(int(state.range(0)));
  ImportOptions options;
  const int format = int(state.range(1));
  const std::string file = format == 0   ? to_binary_stl(mesh)
                           : format == 1 ? to_obj(mesh)
                                         : to_ascii_ply(mesh);
  options.format = format == 0 ? MeshFormat::stl : format == 1 ? MeshFormat::obj : MeshFormat::ply;
  ImportWorkerPool pool(2, options);
  options.worker_pool = &pool;
  ImportStats sum, st;
  double pooled = 0;
  for (auto _ : state) {
    const ImportedMesh m = import_mesh(file, options, &st);
    benchmark::DoNotOptimize(m.mesh.faces.data());
    sum.precheck_seconds += st.precheck_seconds, sum.worker_seconds += st.worker_seconds;
    sum.canonical_seconds += st.canonical_seconds, pooled += st.worker_pooled;
  }
  const double n = double(state.iterations());
  state.counters["precheck_ms"] = 1e3 * sum.precheck_seconds / n;
  state.counters["worker_ms"] = 1e3 * sum.worker_seconds / n;
  state.counters["canonical_ms"] = 1e3 * sum.canonical_seconds / n;
  state.counters["pooled"] = pooled / n;
  state.SetLabel(format == 0 ? "binary STL" : format == 1 ? "OBJ" : "ASCII PLY");
}
BENCHMARK(BM_ImportPooled)
    ->ArgsProduct({{10000, 100000}, {0, 1, 2}})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace quadgrasp

BENCHMARK_MAIN();
