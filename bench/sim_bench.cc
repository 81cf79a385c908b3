// Speed of the MuJoCo replay of the three canonical gaits on the default grid (N = 32, end
// refinement 2): one gait step, and one step plus the Floquet multipliers (8 more one-step replays).
// Run: ./build/bench/sim_bench   (figures in README, "Performance")
#include <benchmark/benchmark.h>

#include <map>

#include "optimize/optimize.h"
#include "sim/sim.h"

namespace gaitopt::sim {
namespace {

// The optimum at (V, D) as `gaitopt optimize` finds it by default (grids 8, 16, 32, m = 2).
struct Gait {
  GaitProblem problem;
  Eigen::VectorXd z;
};

const Gait& CanonicalGait(int index) {
  static std::map<int, Gait> gaits;
  auto found = gaits.find(index);
  if (found != gaits.end()) return found->second;
  constexpr double kPoints[3][2] = {{0.5, 0.5}, {0.7, 1.0}, {1.5, 0.5}};  // walk, pendular, impulsive
  GaitProblem p;
  p.speed = kPoints[index][0];
  p.step_length = kPoints[index][1];
  p.end_refinement = 2;
  SolveOptions o;
  o.intervals = {8, 16, 32};
  o.starts = 2;
  const OptimizeResult r = Optimize(p, o);
  return gaits[index] = Gait{r.problem, r.z};
}

void BM_ReplayOneStep(benchmark::State& state) {
  const Gait& g = CanonicalGait(static_cast<int>(state.range(0)));
  const Model model(Model::DefaultPath());
  ReplayOptions o;
  o.floquet = false;
  int timesteps = 0;
  for (auto _ : state) {
    const ReplayReport r = Replay(model, g.problem, g.z, o);
    timesteps = r.timestep_count;
    benchmark::DoNotOptimize(r.cost_mujoco);
  }
  state.counters["rk4_steps"] = timesteps;
}
BENCHMARK(BM_ReplayOneStep)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("walk0_pendular1_impulsive2")
    ->Unit(benchmark::kMillisecond);

void BM_ReplayWithFloquet(benchmark::State& state) {
  const Gait& g = CanonicalGait(static_cast<int>(state.range(0)));
  const Model model(Model::DefaultPath());
  const ReplayOptions o;
  for (auto _ : state) benchmark::DoNotOptimize(Replay(model, g.problem, g.z, o).floquet_multipliers);
}
BENCHMARK(BM_ReplayWithFloquet)
    ->Arg(0)
    ->Arg(1)
    ->Arg(2)
    ->ArgName("walk0_pendular1_impulsive2")
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaitopt::sim

BENCHMARK_MAIN();
