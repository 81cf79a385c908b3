// Speed of the MuJoCo replay: one gait step at h = 1e-3, and the Floquet multipliers.
// Run: ./build/bench/sim_bench   (figures in README, "Performance")
#include <benchmark/benchmark.h>

#include "sim/sim.h"

namespace gaitopt::sim {
namespace {

// The walking optimum at (0.5, 0.5), N = 16: one step is 1 time unit, 1024 RK4 steps.
struct Fixture {
  GaitProblem problem;
  Eigen::VectorXd z;
  Fixture() {
    problem.speed = 0.5;
    problem.step_length = 0.5;
    problem.intervals = 16;
    z = SolveFrom(problem, WalkingStart(problem).z, SolveOptions()).z;
  }
};

void BM_ReplayOneStep(benchmark::State& state) {
  static const Fixture f;
  const Model model(Model::DefaultPath());
  ReplayOptions o;
  o.floquet = false;
  for (auto _ : state) benchmark::DoNotOptimize(Replay(model, f.problem, f.z, o).cost_mujoco);
}
BENCHMARK(BM_ReplayOneStep)->Unit(benchmark::kMillisecond);

void BM_ReplayWithFloquet(benchmark::State& state) {
  static const Fixture f;
  const Model model(Model::DefaultPath());
  const ReplayOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(Replay(model, f.problem, f.z, o).floquet_multipliers);
}
BENCHMARK(BM_ReplayWithFloquet)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaitopt::sim

BENCHMARK_MAIN();
