// Scoring benchmarks: the soft-contact Ferrari-Canny epsilon (qhull in 6-D).
#include <benchmark/benchmark.h>

#include "core/mechanics/stability.h"

namespace quadgrasp {
namespace {

void BM_FerrariCannyEpsilon(benchmark::State& state) {
  const std::vector<SoftContact> contacts = {{{0.04, 0, 0}, {-1, 0, 0}, 0.005},
                                             {{-0.04, 0, 0}, {1, 0, 0}, 0.005}};
  for (auto _ : state)
    benchmark::DoNotOptimize(
        ferrari_canny_epsilon(contacts, 0.5, Eigen::Vector3d::Zero(), 0.04, int(state.range(0))));
}
BENCHMARK(BM_FerrariCannyEpsilon)->Arg(6)->Arg(8)->Arg(16)->Arg(24)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace quadgrasp

BENCHMARK_MAIN();
