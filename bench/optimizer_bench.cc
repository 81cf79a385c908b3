// Speed of the optimiser: one single-start SLSQP solve per grid size, one full gradient, and the
// whole multi-start solve on 1 and 2 threads.
// Run: ./build/bench/optimizer_bench [--solver=slsqp|ipopt]   (figures in README, "Performance")
// --solver sets the solver of the whole multi-grid solves (BM_OptimizeJobs), as gaitopt's --solver.
#include <benchmark/benchmark.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <string>

#include "analytic/collisional.h"
#include "optimize/optimize.h"
#ifdef GAITOPT_HAVE_IPOPT
#include "model/trajectory.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "transcription/single_shooting.h"
#endif

namespace gaitopt {
namespace {

// The solver of the multi-grid solves; null: SLSQP.
std::shared_ptr<const ExternalSolver> g_solver;

GaitProblem Walking(int intervals) {
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.5;
  p.intervals = intervals;
  return p;
}

// Times SolveFrom(p, z0, options), and counts its objective evaluations.
void TimeSolves(benchmark::State& state, const GaitProblem& p, const Eigen::VectorXd& z0,
                const SolveOptions& options) {
  int evaluations = 0;
  for (auto _ : state) {
    const SolveRecord r = SolveFrom(p, z0, options);
    if (r.status != SolveStatus::kConverged) state.SkipWithError("solve did not converge");
    evaluations = r.evaluations;
  }
  state.counters["evaluations"] = evaluations;
}

// One solve from the walking-like start at (V, D) = (0.5, 0.5).
void BM_SolveWalking(benchmark::State& state) {
  const GaitProblem p = Walking(static_cast<int>(state.range(0)));
  TimeSolves(state, p, WalkingStart(p).z, SolveOptions{});
}
BENCHMARK(BM_SolveWalking)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// The same on the end-refined grid of the CLI's default, m = 2 (T11).
void BM_SolveWalkingEndRefined(benchmark::State& state) {
  GaitProblem p = Walking(static_cast<int>(state.range(0)));
  p.end_refinement = 2;
  TimeSolves(state, p, WalkingStart(p).z, SolveOptions{});
}
BENCHMARK(BM_SolveWalkingEndRefined)->Arg(8)->Arg(16)->Arg(32)->Arg(64)->Unit(benchmark::kMillisecond);

// One solve from the walking-like start at (V, D) = (0.7, 1.0), the pendular run.
void BM_SolvePendular(benchmark::State& state) {
  GaitProblem p = Walking(static_cast<int>(state.range(0)));
  p.speed = 0.7;
  p.step_length = 1.0;
  const Eigen::VectorXd z0 = WalkingStart(p).z;
  const SolveOptions options;
  for (auto _ : state) benchmark::DoNotOptimize(SolveFrom(p, z0, options));
}
BENCHMARK(BM_SolvePendular)->Arg(8)->Arg(16)->Arg(32)->Unit(benchmark::kMillisecond);

// A continuation solve, as on the map's finer grids: N = 64 from the resampled N = 32 optimum of
// the walk at (0.348, 0.804), with the force variables as they are (0) or equilibrated (1, T10).
void BM_WarmSolve(benchmark::State& state) {
  GaitProblem p = Walking(32);
  p.speed = 0.34782608695652173;
  p.step_length = 0.80434782608695654;
  SolveOptions options;
  const SolveRecord coarse = SolveFrom(p, WalkingStart(p).z, options);
  GaitProblem fine = p;
  fine.intervals = 64;
  const Eigen::VectorXd z0 = ResampleDecision(coarse.z, fine);
  options.equilibrate_forces = state.range(0) != 0;
  TimeSolves(state, fine, z0, options);
}
BENCHMARK(BM_WarmSolve)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The whole solve of `gaitopt optimize --speed V --step D` at its defaults (N = 8, 16, 32, four
// starts per grid, end refinement 2, refinement to 2.5e-4 up to N = 64) on 1 or 2 threads
// (SolveOptions::jobs), in wall-clock time: the speed-up of --jobs. Args: V x 100, D x 100, jobs.
void BM_OptimizeJobs(benchmark::State& state) {
  GaitProblem p;
  p.speed = static_cast<double>(state.range(0)) / 100;
  p.step_length = static_cast<double>(state.range(1)) / 100;
  p.end_refinement = 2;
  SolveOptions options;
  options.refine_tol = 2.5e-4;
  options.max_intervals = 64;
  options.jobs = static_cast<int>(state.range(2));
  options.solver = g_solver;
  for (auto _ : state) {
    const OptimizeResult r = Optimize(p, options);
    if (r.status != SolveStatus::kConverged) state.SkipWithError("solve did not converge");
    state.counters["solves"] = static_cast<double>(r.solves.size());
  }
}
BENCHMARK(BM_OptimizeJobs)
    ->Args({50, 50, 1})
    ->Args({50, 50, 2})
    ->Args({80, 130, 1})
    ->Args({80, 130, 2})
    ->Args({30, 150, 1})
    ->Args({30, 150, 2})
    ->UseRealTime()
    ->Unit(benchmark::kMillisecond);

// Cost, constraints and their full Jacobian at a fresh point (cache defeated), N = 32.
void BM_Gradient(benchmark::State& state) {
  const GaitProblem p = Walking(static_cast<int>(state.range(0)));
  Transcription t(p);
  Eigen::VectorXd z = RandomStart(p, 1, 0);
  for (auto _ : state) {
    z[DecisionLayout::kForce0] += 1e-9;
    benchmark::DoNotOptimize(t.Evaluate(z).cost);
  }
}
BENCHMARK(BM_Gradient)->Arg(32)->Unit(benchmark::kMicrosecond);

// The same at the walking optimum, where the force has its sharp collisional peaks.
void BM_GradientAtOptimum(benchmark::State& state) {
  const GaitProblem p = Walking(static_cast<int>(state.range(0)));
  Eigen::VectorXd z = SolveFrom(p, WalkingStart(p).z, SolveOptions()).z;
  Transcription t(p);
  for (auto _ : state) {
    z[DecisionLayout::kForce0] += 1e-12;
    benchmark::DoNotOptimize(t.Evaluate(z).cost);
  }
}
BENCHMARK(BM_GradientAtOptimum)->Arg(32)->Unit(benchmark::kMicrosecond);

// The exact, unsmoothed evaluation with the work split at zeros of the power, N = 32.
void BM_ExactCost(benchmark::State& state) {
  const GaitProblem p = Walking(static_cast<int>(state.range(0)));
  const Eigen::VectorXd z = RandomStart(p, 1, 0);
  for (auto _ : state) benchmark::DoNotOptimize(EvaluateGait(p, z).cost);
}
BENCHMARK(BM_ExactCost)->Arg(32)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace gaitopt

// Google Benchmark's main, with --solver taken out of the arguments first.
int main(int argc, char** argv) {
  int kept = 1;
  for (int i = 1; i < argc; ++i) {
    if (std::strncmp(argv[i], "--solver=", 9) != 0) {
      argv[kept++] = argv[i];
      continue;
    }
    const std::string name = argv[i] + 9;
#ifdef GAITOPT_HAVE_IPOPT
    if (name == "ipopt") {
      gaitopt::g_solver = gaitopt::IpoptSolver();
      continue;
    }
#endif
    if (name != "slsqp") {
      std::fprintf(stderr, "optimizer_bench: --solver=%s: unknown solver (slsqp or ipopt, if built)\n",
                   name.c_str());
      return 2;
    }
  }
  argc = kept;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 2;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
