// The shared store's values (issue 14): what decoding and checking a stored mesh and a
// stored segmentation costs, against segmenting the mesh again, on the project's bottle
// (19k faces at resolution 1). The Redis call itself is measured over HTTP by
// tests/bench/store_load.sh (quadgrasp_store_operation_seconds).
//   build/bin/store_bench
#include <benchmark/benchmark.h>

#include "core/import/mesh_canonical.h"
#include "core/segmentation/segmentation.h"
#include "core/shapes/mesh_generators.h"
#include "server/service/mesh_cache.h"
#include "server/service/stored_mesh.h"
#include "server/service/stored_segmentation.h"

namespace quadgrasp::server {
namespace {

struct Bottle {
  ImportedMesh mesh;
  Segmentation segmentation;
  std::string mesh_value, segmentation_value;
};

const Bottle& bottle() {
  static const Bottle b = [] {
    const Mesh m = make_pet_bottle();
    Bottle b{canonical_mesh(m.vertices, m.faces, LengthUnit::m, {}), {}, {}, {}};
    b.segmentation = segment(b.mesh.mesh, SegmentationOptions{});
    b.mesh_value = encode_stored_mesh(b.mesh);
    b.segmentation_value = encode_stored_segmentation(b.segmentation, b.mesh, "key");
    return b;
  }();
  return b;
}

void faces_counter(benchmark::State& state) {
  state.counters["faces"] = double(bottle().mesh.mesh.faces.size());
}

void BM_EncodeStoredMesh(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(encode_stored_mesh(bottle().mesh));
  state.counters["bytes"] = double(bottle().mesh_value.size());
  faces_counter(state);
}
BENCHMARK(BM_EncodeStoredMesh)->Unit(benchmark::kMillisecond);

void BM_DecodeStoredMesh(benchmark::State& state) {  // parse, hash to the id, check
  const Bottle& b = bottle();
  for (auto _ : state)
    benchmark::DoNotOptimize(decode_stored_mesh(b.mesh_value, b.mesh.info.mesh_id, {}, nullptr));
  faces_counter(state);
}
BENCHMARK(BM_DecodeStoredMesh)->Unit(benchmark::kMillisecond);

void BM_EncodeStoredSegmentation(benchmark::State& state) {
  const Bottle& b = bottle();
  for (auto _ : state)
    benchmark::DoNotOptimize(encode_stored_segmentation(b.segmentation, b.mesh, "key"));
  state.counters["bytes"] = double(b.segmentation_value.size());
  faces_counter(state);
}
BENCHMARK(BM_EncodeStoredSegmentation)->Unit(benchmark::kMillisecond);

void BM_DecodeStoredSegmentation(benchmark::State& state) {  // digest, structure checks
  const Bottle& b = bottle();
  const std::vector<double> levels = SegmentationOptions{}.levels_m;
  for (auto _ : state)
    benchmark::DoNotOptimize(
        decode_stored_segmentation(b.segmentation_value, b.mesh, "key", levels, nullptr));
  faces_counter(state);
}
BENCHMARK(BM_DecodeStoredSegmentation)->Unit(benchmark::kMillisecond);

// What the stored segmentation saves: segmenting the same mesh.
void BM_SegmentInstead(benchmark::State& state) {
  for (auto _ : state) benchmark::DoNotOptimize(segment(bottle().mesh.mesh, SegmentationOptions{}));
  faces_counter(state);
}
BENCHMARK(BM_SegmentInstead)->Unit(benchmark::kMillisecond);

// A cache entry from the stored segmentation (the planning structures only) against
// one made from scratch (segmentation beside the structures): what a replica pays for a
// mesh another one segmented, and what it would pay without the store's segmentation.
void BM_EntryFromStoredSegmentation(benchmark::State& state) {
  auto mesh = std::make_shared<const ImportedMesh>(bottle().mesh);
  for (auto _ : state)
    benchmark::DoNotOptimize(
        prepare_mesh(mesh, SegmentationOptions{}.levels_m, {},
                     std::make_shared<const Segmentation>(bottle().segmentation)));
  faces_counter(state);
}
BENCHMARK(BM_EntryFromStoredSegmentation)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EntryFromScratch(benchmark::State& state) {
  auto mesh = std::make_shared<const ImportedMesh>(bottle().mesh);
  for (auto _ : state)
    benchmark::DoNotOptimize(prepare_mesh(mesh, SegmentationOptions{}.levels_m, {}));
  faces_counter(state);
}
BENCHMARK(BM_EntryFromScratch)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace quadgrasp::server

BENCHMARK_MAIN();
