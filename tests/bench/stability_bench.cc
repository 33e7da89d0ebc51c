// Scoring benchmarks: the soft-contact Ferrari-Canny epsilon (qhull in 6-D) and the grip
// force a load needs (one 6 × 7 SVD and a bisection).
#include <benchmark/benchmark.h>

#include "core/mechanics/grip_force.h"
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

// A 350 g bottle held 22 mm beside its centre of mass by slightly non-antipodal pads
// (arg 0), and the same with the weight through the axis (arg 1).
void BM_RequiredGripForce(benchmark::State& state) {
  const SoftContact a{{-0.031, 0.002, -0.001}, Eigen::Vector3d(1, 0.05, -0.08).normalized(), 0.004};
  const SoftContact b{{0.029, -0.001, 0.003}, Eigen::Vector3d(-1, 0.03, 0.02).normalized(), 0.006};
  const GripLoad load{{0, 0, -0.35 * 9.81}, {0, state.range(0) == 0 ? 0.022 : 0.0, 0.05}};
  for (auto _ : state) benchmark::DoNotOptimize(required_grip_force(a, b, 0.5, load));
}
BENCHMARK(BM_RequiredGripForce)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace quadgrasp

BENCHMARK_MAIN();
