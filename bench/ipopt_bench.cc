// IPOPT on the sparse multiple-shooting form beside the paper's SLSQP, in the same run:
// one cold single-start walking solve at (V, D) = (0.5, 0.5) per grid size, one core; IPOPT to
// N = 512, SLSQP to 128 (8.4 s there), so that the speed-up at N = 32, 64, 128 is the ratio of two
// rows of one run. The warm chains 8 -> 16 -> ... -> 128 and -> 512 on both grids, and to 256 in the
// slow corner (V = 0.1) with and without the continuation in the smoothing width.
// Run: ./build/bench/ipopt_bench
#include <benchmark/benchmark.h>

#include "optimize/optimize.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "tests/solvers/ipopt/walk_problem.h"
#include "transcription/multiple_shooting.h"

namespace gaitopt {
namespace {

using testing::Walk;

// Arguments: N, end refinement m; `options` for the solve.
void IpoptWalking(benchmark::State& state, const IpoptOptions& options) {
  const GaitProblem p = Walk(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const StartPoint start = WalkingStart(p);
  IpoptRecord r;
  for (auto _ : state) {
    r = SolveWithIpopt(p, start, options);
    if (r.status != SolveStatus::kConverged) state.SkipWithError("IPOPT did not converge");
  }
  state.counters["iterations"] = r.iterations;
  state.counters["C"] = r.smoothed_cost;
}

void BM_SlsqpWalking(benchmark::State& state) {
  const GaitProblem p = Walk(static_cast<int>(state.range(0)), static_cast<int>(state.range(1)));
  const Eigen::VectorXd z0 = WalkingStart(p).z;
  SolveRecord r;
  for (auto _ : state) {
    r = SolveFrom(p, z0, SolveOptions{});
    if (r.status != SolveStatus::kConverged) state.SkipWithError("SLSQP did not converge");
  }
  state.counters["evaluations"] = r.evaluations;
  state.counters["C"] = r.smoothed_cost;
}

// Grid sizes N up to `finest` on the even (m = 0) and the end-refined (m = 2) grid.
template <int finest>
void Grids(benchmark::internal::Benchmark* b) {
  for (const int m : {0, 2}) {
    for (const int n : {8, 32, 64, 128, 256, 512}) {
      if (n <= finest) b->Args({n, m});
    }
  }
  b->ArgNames({"N", "m"})->Unit(benchmark::kMillisecond);
}
void BM_IpoptWalking(benchmark::State& state) {
  IpoptWalking(state, {});
}
BENCHMARK(BM_IpoptWalking)->Apply(Grids<512>);
// The same with MUMPS's SCOTCH ordering (mumps_pivot_order 3) instead of IPOPT's default (7, which
// picks METIS here): a different factor, so different iterates at the rounding level
// (docs/performance.md, "The second solver").
void BM_IpoptWalkingScotch(benchmark::State& state) {
  IpoptOptions options;
  options.extra = {{"mumps_pivot_order", "3"}};
  IpoptWalking(state, options);
}
BENCHMARK(BM_IpoptWalkingScotch)->Apply(Grids<512>);

// The warm chain N = 8 -> 16 -> ... -> finest from `p` (its N replaced), each grid from the
// previous one's optimum resampled, with the warm-start pushes; `options` for every solve. Its
// total iterations; a failure anywhere is reported.
int WarmChain(benchmark::State& state, GaitProblem p, int finest, const IpoptOptions& options) {
  p.intervals = 8;
  IpoptRecord r = SolveWithIpopt(p, WalkingStart(p), options);
  int iterations = r.iterations;
  IpoptOptions warm = options;
  warm.warm_start = true;
  for (int n = 16; n <= finest; n *= 2) {
    StartPoint solved;
    solved.z = r.z;
    solved.knot_states = r.knot_states;
    p.intervals = n;
    r = SolveWithIpopt(p, ResampleStart(solved, p), warm);
    iterations += r.iterations;
    if (r.status != SolveStatus::kConverged)
      state.SkipWithError("IPOPT did not converge on a grid of the chain");
  }
  state.counters["C"] = r.smoothed_cost;
  return iterations;
}

// The chain at (0.5, 0.5) to range(0); argument m as above.
void BM_IpoptWarmChain(benchmark::State& state) {
  int iterations = 0;
  for (auto _ : state) {
    iterations =
        WarmChain(state, Walk(8, static_cast<int>(state.range(1))), static_cast<int>(state.range(0)), {});
  }
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_IpoptWarmChain)
    ->Args({128, 0})
    ->Args({512, 0})
    ->Args({128, 2})
    ->Args({512, 2})
    ->ArgNames({"N", "m"})
    ->Unit(benchmark::kMillisecond);
// The slow corner: the chain to N = 256 at V = 0.1, D = range(0) / 10, end-refined, with the
// continuation in the smoothing width (range(1) = 1, the default) or without it (0).
void BM_IpoptSlowWarmChain(benchmark::State& state) {
  GaitProblem p = Walk(8, 2);
  p.speed = 0.1;
  p.step_length = 0.1 * static_cast<double>(state.range(0));
  IpoptOptions o;
  if (state.range(1) == 0) o.smoothing_continuation_ratio = 0;
  int iterations = 0;
  for (auto _ : state) iterations = WarmChain(state, p, 256, o);
  state.counters["iterations"] = iterations;
}
BENCHMARK(BM_IpoptSlowWarmChain)
    ->ArgsProduct({{5, 10, 15}, {0, 1}})
    ->ArgNames({"D10", "continuation"})
    ->Unit(benchmark::kMillisecond)
    ->Iterations(1);
BENCHMARK(BM_SlsqpWalking)->Apply(Grids<128>)->Iterations(1);

// One MultipleShooting::HessianValues call, with sigma = 1 and unit multipliers (its cost does not
// depend on their values), at the walking start (point 0) or at IPOPT's optimum from it (point 1),
// whose sharper leg power takes more integration steps; arguments N, point; even grid.
void BM_HessianValues(benchmark::State& state) {
  const GaitProblem p = Walk(static_cast<int>(state.range(0)), 0);
  MultipleShooting t(p);
  const StartPoint start = WalkingStart(p);
  Eigen::VectorXd w = ToMultipleShooting(p, start.z);
  if (state.range(1) == 1) {
    const IpoptRecord r = SolveWithIpopt(p, start);
    w = ToMultipleShooting(p, r.z, r.knot_states);
  }
  const Eigen::VectorXd lambda = Eigen::VectorXd::Ones(t.num_constraints());
  std::vector<double> values(t.hessian_rows().size());
  for (auto _ : state) {
    t.HessianValues(w, 1.0, lambda, values.data());
    benchmark::DoNotOptimize(values.data());
  }
}
BENCHMARK(BM_HessianValues)
    ->ArgsProduct({{8, 32, 128}, {0, 1}})
    ->ArgNames({"N", "point"})
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace gaitopt

BENCHMARK_MAIN();
