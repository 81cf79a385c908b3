// IPOPT on the sparse multiple-shooting form beside the paper's SLSQP, in the same run (issue 12):
// one cold single-start walking solve at (V, D) = (0.5, 0.5) per grid size, one core.
// Run: ./build/bench/ipopt_bench
#include <benchmark/benchmark.h>

#include "ipopt/ipopt_solver.h"

namespace gaitopt {
namespace {

GaitProblem Walking(int intervals, int end_refinement) {
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.5;
  p.intervals = intervals;
  p.end_refinement = end_refinement;
  return p;
}

// Arguments: N, end refinement m.
void BM_IpoptWalking(benchmark::State& state) {
  const GaitProblem p = Walking(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const StartPoint start = WalkingStart(p);
  IpoptRecord r;
  for (auto _ : state) {
    r = SolveWithIpopt(p, start);
    if (r.status != SolveStatus::kConverged) state.SkipWithError("IPOPT did not converge");
  }
  state.counters["iterations"] = r.iterations;
  state.counters["C"] = r.smoothed_cost;
}

void BM_SlsqpWalking(benchmark::State& state) {
  const GaitProblem p = Walking(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Eigen::VectorXd z0 = WalkingStart(p).z;
  SolveRecord r;
  for (auto _ : state) {
    r = SolveFrom(p, z0, SolveOptions{});
    if (r.status != SolveStatus::kConverged) state.SkipWithError("SLSQP did not converge");
  }
  state.counters["evaluations"] = r.evaluations;
  state.counters["C"] = r.smoothed_cost;
}

void Grids(benchmark::internal::Benchmark* b) {
  for (const int m : {0, 2}) {
    for (const int n : {8, 32, 64, 128}) b->Args({n, m});
  }
  b->ArgNames({"N", "m"})->Unit(benchmark::kMillisecond);
}
BENCHMARK(BM_IpoptWalking)->Apply(Grids);
BENCHMARK(BM_SlsqpWalking)->Apply(Grids)->Iterations(1);

}  // namespace
}  // namespace gaitopt

BENCHMARK_MAIN();
