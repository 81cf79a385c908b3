// Optimize: multi-start on each grid, warm starts from the previous grid, refinement and the
// extrapolation of C in 1/n (Methods, "Numerical solution of the optimal control problem").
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
#include "optimize/optimize.h"
#include "util/parallel.h"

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

// A solved gait of `problem` as a start. One that came through multiple shooting is solved from by
// multiple shooting straight away: its single shot failed, and on another grid it would again,
// after the whole evaluation budget.
StartPoint FromSolve(const GaitProblem& problem, const SolveRecord& solve) {
  StartPoint start = SolvedStart(problem, solve.z, solve.segment_starts);
  start.single_shot_misses |= solve.segments > 1;
  return start;
}

// Solves p from `start` by the paper's single shooting and, where that does not converge, again
// through multiple shooting (a long stance over an inverted pendulum is an ill-conditioned single
// shot); by multiple shooting straight away where the start's single shot is known to miss.
// Appends every solve to `solves`, the single shot as `index`, the multiple shooting as
// `retry_index`. True if the last converged.
bool SolveAndRecord(const GaitProblem& p, const StartPoint& start, StartKind kind, int index, int retry_index,
                    const SolveOptions& options, std::vector<SolveRecord>& solves) {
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
    const bool from_solved_gait = kind == StartKind::kWarm || kind == StartKind::kFinest;
    if (record(options.solver->solve(p, start, from_solved_gait, options), index)) return true;
    if (p.intervals > options.slsqp_fallback_max_intervals) return false;
  }
  if (!(start.single_shot_misses && shooting) && record(SolveFrom(p, start.z, options), index)) return true;
  return shooting &&
         record(SolveFromMultipleShooting(p, start, ShootingSegments(p, options), options), retry_index);
}

}  // namespace

// The collisional gaits of (V, D), whose least cost bounds every grid's C from below (the limit
// F_max -> infinity of the paper's problem); none where tension is allowed, (V, D) has none, or on
// a slope (the level-ground formulas).
std::optional<CollisionalGaits> LeastWorkLimit(const GaitProblem& p) {
  if (p.force_min < 0 || p.slope != 0) return std::nullopt;
  try {
    return Collisional(p.speed, p.step_length);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

namespace {

// The state of one multi-grid solve, stage by stage: the grids so far, the result being built, and
// the converged grids' best costs, which the refinement, the order check and the fits read.
struct MultiGrid {
  const GaitProblem& base;
  const SolveOptions& options;
  SolveOptions continuation;  // for the solves that continue from a solved gait of the same (V, D)
  OptimizeResult out;
  std::vector<int> grids;
  std::vector<int> converged_grids;
  std::vector<double> converged_costs;
  int previous_best = -1;
  size_t finest_first = 0;  // first solve of the current (in the end, the finest) grid

  MultiGrid(const GaitProblem& b, const SolveOptions& o) : base(b), options(o), continuation(o) {
    continuation.equilibrate_forces = true;
  }

  GaitProblem OnGrid(int intervals) const {
    GaitProblem p = base;
    p.intervals = intervals;
    return p;
  }

  // The extrapolation variable of each converged grid, tau_s / h.
  std::vector<double> ConvergedSizes() const {
    std::vector<double> sizes;
    for (const int n : converged_grids) sizes.push_back(OnGrid(n).grid_size());
    return sizes;
  }

  // The starts of grid p: the seeded ones (walking-, running-, pendular-like, then random), the
  // previous grid's best, the extra starts; a walking-like one where there is no other.
  std::vector<std::pair<StartKind, StartPoint>> StartsOn(const GaitProblem& p) const {
    std::vector<std::pair<StartKind, StartPoint>> starts;
    const bool seeded = options.starts_on_every_grid || p.intervals == grids.front() || previous_best < 0;
    for (int k = 0; seeded && k < options.starts; ++k) {
      if (k == 0)
        starts.emplace_back(StartKind::kWalking, WalkingStart(p));
      else if (k == 1)
        starts.emplace_back(StartKind::kRunning, StartPoint{RunningStart(p), {}});
      else if (k == 2)
        starts.emplace_back(StartKind::kPendular, PendularStart(p));
      else
        starts.emplace_back(StartKind::kRandom, StartPoint{RandomStart(p, options.seed, k), {}});
    }
    if (previous_best >= 0) {
      const SolveRecord& warm = out.solves[previous_best];
      starts.emplace_back(StartKind::kWarm, ResampleStart(FromSolve(OnGrid(warm.intervals), warm), p));
    }
    for (size_t k = 0; seeded && k < options.extra_starts.size(); ++k) {
      starts.emplace_back(StartKind::kNeighbour, ResampleStart(options.extra_starts[k], p));
    }
    if (starts.empty()) starts.emplace_back(StartKind::kWalking, WalkingStart(p));
    return starts;
  }

  // Every start of grid n, in parallel, recorded in start order; its best is the cheapest converged
  // solve, a tie to the earlier record, so that the next grid's warm start does not depend on the
  // thread count.
  void SolveGrid(int n) {
    const GaitProblem p = OnGrid(n);
    const std::vector<std::pair<StartKind, StartPoint>> starts = StartsOn(p);
    const size_t first = out.solves.size();
    finest_first = first;
    std::vector<std::vector<SolveRecord>> per_start(starts.size());
    ParallelFor(static_cast<int>(starts.size()), options.jobs, [&](int k) {
      const SolveOptions& o = starts[k].first == StartKind::kWarm ? continuation : options;
      SolveAndRecord(p, starts[k].second, starts[k].first, k, static_cast<int>(starts.size()) + k, o,
                     per_start[k]);
    });
    for (std::vector<SolveRecord>& records : per_start) {
      for (SolveRecord& r : records) out.solves.push_back(std::move(r));
    }
    int best = -1;
    for (size_t i = first; i < out.solves.size(); ++i) {
      const SolveRecord& r = out.solves[i];
      if (r.status != SolveStatus::kConverged) continue;
      if (best < 0 || r.cost < out.solves[best].cost) best = static_cast<int>(i);
    }
    out.best_per_grid.push_back(best);
    if (best >= 0) {
      converged_grids.push_back(n);
      converged_costs.push_back(out.solves[best].cost);
      previous_best = best;
    }
  }

  // Whether the two fits agree to refine_tol, the finest C is within half the limit of the
  // quadratic fit, and that fit lies above the least-work collisional gait (T9).
  bool RefinedEnough(const std::optional<CollisionalGaits>& limit) const {
    const double linear = ExtrapolateCost(ConvergedSizes(), converged_costs, 1);
    const double quadratic = ExtrapolateCost(ConvergedSizes(), converged_costs, 2);
    // Also where the finest grid is still half again above the limit: there the three grids can
    // happen to lie on one power of N that the finer grids leave, and the fits agree by chance
    // (at (0.18, 0.33) to 1e-5, both 2e-3 low).
    const double excess = converged_costs.back() - quadratic;
    // And where the quadratic fit lies below the least-work collisional gait, a lower bound of the
    // limit: the fits agree by chance there as well (at (0.27, 0.26) C(8), C(16), C(32) have
    // p = 1.00005 and both fits are 2.3e-4 low; with 64 and 128 added the quadratic is 1e-6 high).
    const bool below_bound = limit && quadratic < (1 - options.refine_tol) * limit->optimal_cost;
    const double scale = CostErrorScale(quadratic, base.slope);
    return std::abs(quadratic - linear) <= options.refine_tol * scale && excess <= 0.5 * scale &&
           !below_bound;
  }

  // Refinement (T9): a grid twice the finest, from the finest solution, while the fits disagree.
  // A refined grid that does not converge is recorded among the solves but not used.
  void Refine() {
    const std::optional<CollisionalGaits> limit =
        options.refine_tol > 0 ? LeastWorkLimit(base) : std::nullopt;
    while (options.refine_tol > 0 && converged_grids.size() >= 3 && converged_grids.back() == grids.back() &&
           2 * grids.back() <= options.max_intervals) {
      if (RefinedEnough(limit)) break;
      const SolveRecord& finest = out.solves[out.best_per_grid.back()];
      const GaitProblem p = OnGrid(2 * grids.back());
      const StartPoint start = ResampleStart(FromSolve(OnGrid(grids.back()), finest), p);
      if (!SolveAndRecord(p, start, StartKind::kWarm, 0, 1, continuation, out.solves)) break;
      grids.push_back(p.intervals);
      out.best_per_grid.push_back(static_cast<int>(out.solves.size()) - 1);
      converged_grids.push_back(p.intervals);
      converged_costs.push_back(out.solves.back().cost);
    }
  }

  // The extrapolation checks itself: where C(N) turns on the three finest grids, or its observed
  // order (T8) is below 0.5 or above 2, a coarser grid has most likely stayed above the finest's
  // branch, and the fit would mix two branches. Each coarser grid is then solved once more from the
  // finest solution, resampled onto it, and keeps the cheaper optimum. (Where instead the finest
  // grid is stuck, or the order is genuine, as for short impulsive runs, nothing cheaper is found
  // and nothing changes.)
  void ResolveCoarserFromFinest() {
    const bool finest_converged = !converged_grids.empty() && converged_grids.back() == grids.back();
    if (!finest_converged || converged_grids.size() < 3) return;
    const std::optional<double> order = ObservedOrder(ConvergedSizes(), converged_costs);
    if (LastThreeAreFlat(converged_costs) || (order && *order >= 0.5 && *order <= 2)) return;
    const SolveRecord& finest = out.solves[out.best_per_grid.back()];
    const StartPoint from_finest = FromSolve(OnGrid(grids.back()), finest);
    // One solve per coarser grid, all from the same point: independent, so in parallel.
    const int coarser = static_cast<int>(grids.size()) - 1;
    std::vector<std::vector<SolveRecord>> per_grid(coarser);
    std::vector<char> converged(coarser, 0);
    ParallelFor(coarser, options.jobs, [&](int g) {
      const GaitProblem p = OnGrid(grids[g]);
      converged[g] = SolveAndRecord(p, ResampleStart(from_finest, p), StartKind::kFinest, 0, 1, continuation,
                                    per_grid[g]);
    });
    for (int g = 0; g < coarser; ++g) {
      for (SolveRecord& r : per_grid[g]) out.solves.push_back(std::move(r));
      if (!converged[g]) continue;
      const int best = out.best_per_grid[g];
      if (best < 0 || out.solves.back().cost < out.solves[best].cost)
        out.best_per_grid[g] = static_cast<int>(out.solves.size()) - 1;
    }
    converged_grids.clear();
    converged_costs.clear();
    for (size_t g = 0; g < grids.size(); ++g) {
      if (out.best_per_grid[g] < 0) continue;
      converged_grids.push_back(grids[g]);
      converged_costs.push_back(out.solves[out.best_per_grid[g]].cost);
    }
  }

  // The finest grid decides the result: its best converged solve, else its least violating one.
  void ReportFinest() {
    out.options.intervals = grids;
    int final_index = out.best_per_grid.back();
    if (final_index < 0) {
      final_index = static_cast<int>(finest_first);
      for (size_t i = finest_first; i < out.solves.size(); ++i) {
        if (out.solves[i].max_violation < out.solves[final_index].max_violation)
          final_index = static_cast<int>(i);
      }
    }
    const SolveRecord& final_solve = out.solves[final_index];
    out.problem = OnGrid(grids.back());
    out.solve_index = final_index;
    out.status = final_solve.status;
    out.z = final_solve.z;
    out.segment_starts = final_solve.segment_starts;
    out.max_violation = final_solve.max_violation;
    out.trajectory = EvaluateGait(out.problem, out.z, out.segment_starts);
    out.features = ClassifyGait(out.problem, out.trajectory);
  }

  // The fits of C, and of C_w (S2c: extrapolation commutes with it) through each grid's best gait.
  void Extrapolate() {
    if (out.status != SolveStatus::kConverged || converged_grids.back() != grids.back()) return;
    if (converged_grids.size() >= 2)
      out.cost_extrapolated = ExtrapolateCost(ConvergedSizes(), converged_costs, 1);
    if (converged_grids.size() >= 3) {
      out.cost_extrapolated_quadratic = ExtrapolateCost(ConvergedSizes(), converged_costs, 2);
      out.observed_order = ObservedOrder(ConvergedSizes(), converged_costs);
    }
    out.cost_weighted_extrapolated = out.cost_extrapolated;
    out.cost_weighted_extrapolated_quadratic = out.cost_extrapolated_quadratic;
    if (base.unweighted()) return;
    std::vector<double> weighted;
    for (size_t g = 0; g < grids.size(); ++g) {
      if (out.best_per_grid[g] < 0) continue;
      const SolveRecord& best = out.solves[out.best_per_grid[g]];
      weighted.push_back(EvaluateGait(OnGrid(grids[g]), best.z, best.segment_starts).cost_weighted);
    }
    if (weighted.size() >= 2) out.cost_weighted_extrapolated = ExtrapolateCost(ConvergedSizes(), weighted, 1);
    if (weighted.size() >= 3)
      out.cost_weighted_extrapolated_quadratic = ExtrapolateCost(ConvergedSizes(), weighted, 2);
  }
};

}  // namespace

OptimizeResult Optimize(const GaitProblem& base, const SolveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.intervals.empty()) throw std::invalid_argument("knots: at least one grid size is needed");
  if (options.starts < 1)
    throw std::invalid_argument("starts = " + std::to_string(options.starts) + ": must be >= 1");
  MultiGrid m(base, options);
  m.grids = options.intervals;
  for (size_t g = 1; g < m.grids.size(); ++g) {
    if (m.grids[g] <= m.grids[g - 1])
      throw std::invalid_argument("knots: N = " + std::to_string(m.grids[g]) + " after N = " +
                                  std::to_string(m.grids[g - 1]) + ": the grids must increase, each once");
  }
  for (int n : m.grids) ValidateProblem(m.OnGrid(n));
  m.out.options = options;
  m.out.options.intervals = m.grids;
  for (int n : std::vector<int>(m.grids)) m.SolveGrid(n);
  m.Refine();
  m.ResolveCoarserFromFinest();
  m.ReportFinest();
  m.Extrapolate();
  m.out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return std::move(m.out);
}

}  // namespace gaitopt
