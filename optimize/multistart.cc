// Optimize: multi-start on the grids, basins continued by warm starts, refinement and the
// extrapolation of C in 1/n (Methods, "Numerical solution of the optimal control problem";
// docs/optimizing.md, "Basins").
#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/internal.h"
#include "optimize/multigrid.h"
#include "optimize/optimize.h"

namespace gaitopt {

namespace {

// Segments of multiple shooting on p's grid: of at most about two time units sqrt(l_max/g), two
// e-folding times of the pendulum (an error growth of e^2), and at least
// options.shooting_segments; the smallest such divisor of N.
int ShootingSegments(const GaitProblem& p, const SolveOptions& options) {
  constexpr double kSegmentTime = 2.0;
  const int n = p.intervals;
  const int by_time = static_cast<int>(std::ceil(p.step_time() / kSegmentTime));
  int segments = std::min(n, std::max(options.shooting_segments, by_time));
  while (segments < n && n % segments != 0) ++segments;
  return segments;
}

}  // namespace

// One that came through multiple shooting is solved from by multiple shooting straight away: its
// single shot failed, and on another grid it would again, after the whole evaluation budget.
StartPoint FromSolve(const GaitProblem& problem, const SolveRecord& solve) {
  StartPoint start = SolvedStart(AtSolve(problem, solve), solve.z, solve.segment_starts);
  start.single_shot_misses |= solve.segments > 1;
  if (problem.free_step) start.step_length = solve.step_length;
  return start;
}

GaitProblem AtSolve(const GaitProblem& problem, const SolveRecord& solve) {
  GaitProblem p = problem;
  p.intervals = solve.intervals > 0 ? solve.intervals : p.intervals;
  if (solve.step_length > 0) p.step_length = solve.step_length;
  return p;
}

double Ranked(const GaitProblem& problem, const SolveRecord& solve) {
  return problem.free_step ? solve.objective : solve.cost;
}

// The paper's single shooting is an ill-conditioned shot over a long stance near the top of the
// inverted pendulum; multiple shooting is its retry.
bool SolveAndRecord(const GaitProblem& grid, const StartPoint& start, StartKind kind, int index,
                    int retry_index, const SolveOptions& options, std::vector<SolveRecord>& solves) {
  const GaitProblem p = AtStart(grid, start);  // the start's D, with the free step
  const bool shooting = options.shooting_segments > 1;
  if (StopRequested(options.stop)) throw Interrupted();
  const auto record = [&](SolveRecord r, int start_index) {
    // An external solver stopped by options.stop returns a record; it is not a result.
    if (StopRequested(options.stop)) throw Interrupted();
    r.start = kind;
    r.start_index = start_index;
    solves.push_back(std::move(r));
    return solves.back().status == SolveStatus::kConverged;
  };
  if (options.solver) {
    const bool from_solved_gait = kind == StartKind::kWarm || kind == StartKind::kFinest ||
                                  kind == StartKind::kRelaxedBound || kind == StartKind::kFixedStep;
    if (record(options.solver->solve(p, start, from_solved_gait, options), index)) return true;
    // A warm start's settings (a barrier and bound pushes of 1e-9) leave no room to move far: where
    // the solved gait lies farther from this grid's optimum (a basin first found on this grid's
    // coarser neighbour by a cold solve), the cold settings from the same point are tried once.
    if (from_solved_gait && record(options.solver->solve(p, start, false, options), index)) return true;
    if (p.intervals > options.slsqp_fallback_max_intervals) return false;
  }
  if (!(start.single_shot_misses && shooting) && record(SolveFrom(p, start.z, options), index)) return true;
  return shooting &&
         record(SolveFromMultipleShooting(p, start, ShootingSegments(p, options), options), retry_index);
}

// The collisional gaits of (V, D), whose least cost bounds every grid's C from below (the limit
// F_max -> infinity of the paper's problem); none where tension is allowed, (V, D) has none, or on
// a slope (the level-ground formulas), or with a series tendon, whose muscle work they are not.
// They judge (refinement's stop, the warnings); no start or choice of basin reads them.
std::optional<CollisionalGaits> LeastWorkLimit(const GaitProblem& p) {
  if (p.force_min < 0 || p.slope != 0 || !p.rigid_tendon()) return std::nullopt;
  try {
    return Collisional(p.speed, p.step_length);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

// The reported basin's finest solve decides the result; where no basin converged on the finest
// grid, that grid's least violating solve.
void MultiGrid::ReportFinest() {
  out.options.intervals = grids;
  int final_index = -1;
  if (out.basin >= 0) {
    out.best_per_grid = out.basins[out.basin].per_grid;
    final_index = out.best_per_grid.back();
  } else {
    // No basin reached the finest grid: each grid's cheapest converged solve, as a record.
    out.best_per_grid.assign(grids.size(), -1);
    for (size_t i = 0; i < out.solves.size(); ++i) {
      const SolveRecord& s = out.solves[i];
      const auto g = std::find(grids.begin(), grids.end(), s.intervals) - grids.begin();
      if (s.status != SolveStatus::kConverged || g == static_cast<long>(grids.size())) continue;
      int& best = out.best_per_grid[g];
      if (best < 0 || Ranked(base, s) < Ranked(base, out.solves[best])) best = static_cast<int>(i);
    }
  }
  if (final_index < 0) {
    for (size_t i = 0; i < out.solves.size(); ++i) {
      if (out.solves[i].intervals != grids.back()) continue;
      if (final_index < 0 || out.solves[i].max_violation < out.solves[final_index].max_violation)
        final_index = static_cast<int>(i);
    }
  }
  const SolveRecord& final_solve = out.solves[final_index];
  out.problem = AtSolve(base, final_solve);
  out.problem.intervals = grids.back();
  out.solve_index = final_index;
  out.status = final_solve.status;
  out.z = final_solve.z;
  out.segment_starts = final_solve.segment_starts;
  out.max_violation = final_solve.max_violation;
  out.trajectory = EvaluateGait(out.problem, out.z, out.segment_starts);
  out.features = ClassifyGait(out.problem, out.trajectory);
}

// The fits of C, and of C_w (S2c: extrapolation commutes with it), through the reported basin's
// series.
void MultiGrid::Extrapolate() {
  if (out.status != SolveStatus::kConverged || out.basin < 0) return;
  const auto [sizes, costs] = Series(out.basins[out.basin], true);
  if (costs.size() >= 2) out.cost_extrapolated = ExtrapolateCost(sizes, costs, 1);
  if (costs.size() >= 3) {
    out.cost_extrapolated_quadratic = ExtrapolateCost(sizes, costs, 2);
    out.observed_order = ObservedOrder(sizes, costs);
  }
  out.cost_weighted_extrapolated = out.cost_extrapolated;
  out.cost_weighted_extrapolated_quadratic = out.cost_extrapolated_quadratic;
  if (base.unweighted()) return;
  std::vector<double> weighted;
  for (size_t g = 0; g < grids.size(); ++g) {
    if (out.best_per_grid[g] < 0) continue;
    const SolveRecord& best = out.solves[out.best_per_grid[g]];
    weighted.push_back(
        EvaluateGait(AtSolve(OnGrid(grids[g]), best), best.z, best.segment_starts).cost_weighted);
  }
  if (weighted.size() >= 2) out.cost_weighted_extrapolated = ExtrapolateCost(sizes, weighted, 1);
  if (weighted.size() >= 3) out.cost_weighted_extrapolated_quadratic = ExtrapolateCost(sizes, weighted, 2);
}

OptimizeResult Optimize(const GaitProblem& base, const SolveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.intervals.empty()) throw std::invalid_argument("knots: at least one grid size is needed");
  if (options.starts < 1)
    throw std::invalid_argument("starts = " + std::to_string(options.starts) + ": must be >= 1");
  const std::vector<int>& n = options.intervals;
  for (size_t g = 1; g < n.size(); ++g) {
    if (n[g] <= n[g - 1])
      throw std::invalid_argument("knots: N = " + std::to_string(n[g]) + " after N = " +
                                  std::to_string(n[g - 1]) + ": the grids must increase, each once");
  }
  MultiGrid m(base, options);
  for (const int intervals : n) ValidateProblem(m.OnGrid(intervals));
  m.step_guesses = FreeStepLimit(base);
  m.out.free_step_analytic = m.step_guesses;
  if (!base.rigid_tendon() && !base.free_step && base.slope == 0)
    m.out.spring_mass = SpringMassRunning(base.speed, base.step_length, base.tendon_stiffness);
  m.out.options = options;
  for (size_t g = 0; g < options.intervals.size(); ++g) {
    m.grids.push_back(options.intervals[g]);
    m.SolveGrid(g);
  }
  m.RetryFailedStarts();
  m.SeedFromFixedStep();
  m.RankBasins();
  m.Refine();
  m.ResolveCoarserFromFinest();
  m.RankBasins();
  m.ReportFinest();
  m.Extrapolate();
  m.EstimateBoundEffects();
  DecideAnswer(m.out);
  m.out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::move(m.out);
}

}  // namespace gaitopt
