// Refinement of the contending basins, the coarser grids solved again from the finest, and the
// effect of an active bound (docs/transcription.md, T9; docs/optimizing.md, "Basins").
#include <algorithm>
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "model/trajectory.h"
#include "optimize/internal.h"
#include "optimize/multigrid.h"
#include "optimize/optimize.h"
#include "util/parallel.h"

namespace gaitopt {

namespace {

// Whether a series is refined enough (T9): the linear and quadratic fits agree to refine_tol, the
// quadratic fit of the three grids before the finest (where there are four) agrees with it too,
// and the finest C is within half the limit of the quadratic fit. (Three grids can happen to lie
// on one power of N that the finer grids leave, and then the two fits agree by chance: at
// (0.27, 0.26) C(8), C(16), C(32) have p = 1.00005 and both fits are 2.3e-4 low.)
// `floor` bounds the scale from below: with a series tendon the leg's W+ / D, the work the muscle and
// the spring share, since a spring-mass gait's muscle cost is near 0 (docs/tendon.md); else 0.
bool RefinedEnough(const std::vector<double>& sizes, const std::vector<double>& costs, double tol,
                   double slope, double floor) {
  const double linear = ExtrapolateCost(sizes, costs, 1);
  const double quadratic = ExtrapolateCost(sizes, costs, 2);
  const double scale = std::max(CostErrorScale(quadratic, slope), floor);
  if (std::abs(quadratic - linear) > tol * scale || costs.back() - quadratic > 0.5 * scale) return false;
  if (costs.size() < 4) return false;
  const std::vector<double> s(sizes.begin(), sizes.end() - 1), c(costs.begin(), costs.end() - 1);
  return std::abs(ExtrapolateCost(s, c, 2) - quadratic) <= tol * scale;
}

}  // namespace

double MultiGrid::LegWorkScale(const Basin& b) const {
  if (base.rigid_tendon() || b.per_grid.back() < 0) return 0.0;
  const SolveRecord& s = out.solves[b.per_grid.back()];
  const GaitProblem p = AtSolve(OnGrid(s.intervals), s);
  return EvaluateGait(p, s.z, s.segment_starts).positive_work / p.step_length;
}

// A grid twice the finest, solved from each contending basin's finest solution, while the reported
// basin's fits disagree or another basin could still be cheaper in the limit. A basin whose
// refined solve does not converge stops there; a grid on which none converged is not kept.
void MultiGrid::Refine() {
  while (options.refine_tol > 0 && 2 * grids.back() <= options.max_intervals) {
    RankBasins();
    if (out.basin < 0) return;
    const Basin& reported = out.basins[out.basin];
    const auto [sizes, costs] = Series(reported);
    // A series of fewer than three grids is refined only where its basin was found late (by
    // RetryFailedStarts): else the grids given were too few, and the answer says so.
    const bool born_late = reported.per_grid.front() < 0;
    if ((costs.size() < 3 && !born_late) || reported.per_grid.back() < 0) return;
    std::vector<int> contenders = Contenders();
    if (std::find(contenders.begin(), contenders.end(), out.basin) == contenders.end())
      contenders.push_back(out.basin);
    if (contenders.size() == 1 && costs.size() >= 3 &&
        RefinedEnough(sizes, costs, options.refine_tol, base.slope, LegWorkScale(reported)))
      return;
    const GaitProblem p = OnGrid(2 * grids.back());
    const int count = static_cast<int>(contenders.size());
    std::vector<std::vector<SolveRecord>> records(count);
    std::vector<char> converged(count, 0);
    ParallelFor(count, options.jobs, [&](int k) {
      const SolveRecord& finest = out.solves[out.basins[contenders[k]].per_grid.back()];
      const StartPoint start = ResampleStart(FromSolve(OnGrid(grids.back()), finest), p);
      converged[k] = SolveAndRecord(p, start, StartKind::kWarm, 0, 1, continuation, records[k]);
    });
    grids.push_back(p.intervals);
    for (Basin& b : out.basins) {
      b.per_grid.push_back(-1);
      b.live = false;
    }
    bool any = false;
    for (int k = 0; k < count; ++k) {
      for (SolveRecord& r : records[k]) out.solves.push_back(std::move(r));
      if (!converged[k]) continue;
      out.basins[contenders[k]].per_grid.back() = static_cast<int>(out.solves.size()) - 1;
      out.basins[contenders[k]].live = true;
      any = true;
    }
    if (!any) {
      grids.pop_back();
      for (Basin& b : out.basins) b.per_grid.pop_back();
      return;
    }
  }
}

// The extrapolation checks itself: where the reported basin's C(N) turns on its three finest
// grids, or its observed order (T8) is below 0.5 or above 2, a coarser grid has most likely stayed
// above the finest's branch, and the fit would mix two branches. Each coarser grid is then solved
// once more from the finest solution, resampled onto it, and keeps the cheaper optimum. (Where
// instead the finest grid is stuck, or the order is genuine, as for short impulsive runs, nothing
// cheaper is found and nothing changes.)
void MultiGrid::ResolveCoarserFromFinest() {
  RankBasins();
  if (out.basin < 0) return;
  Basin& basin = out.basins[out.basin];
  const auto [sizes, costs] = Series(basin);
  if (costs.size() < 3) return;
  const std::optional<double> order = ObservedOrder(sizes, costs);
  if (LastThreeAreFlat(costs) || (order && *order >= 0.5 && *order <= 2)) return;
  const StartPoint from_finest = FromSolve(OnGrid(grids.back()), out.solves[basin.per_grid.back()]);
  // One solve per coarser grid, all from the same point: independent, so in parallel.
  const int coarser = static_cast<int>(grids.size()) - 1;
  std::vector<std::vector<SolveRecord>> per_grid(coarser);
  std::vector<char> converged(coarser, 0);
  ParallelFor(coarser, options.jobs, [&](int g) {
    const GaitProblem p = OnGrid(grids[g]);
    converged[g] =
        SolveAndRecord(p, ResampleStart(from_finest, p), StartKind::kFinest, 0, 1, continuation, per_grid[g]);
  });
  for (int g = 0; g < coarser; ++g) {
    for (SolveRecord& r : per_grid[g]) out.solves.push_back(std::move(r));
    if (!converged[g]) continue;
    const int best = basin.per_grid[g];
    if (best < 0 || Ranked(base, out.solves.back()) < Ranked(base, out.solves[best]))
      basin.per_grid[g] = static_cast<int>(out.solves.size()) - 1;
  }
}

// Where the reported gait touches F_max or has tau_s at epsilon, the finest grid once more with the
// bound relaxed (F_max x 10, epsilon / 2), from the reported gait: C's change is the bound's
// effect at this grid, which the answer's error includes.
void MultiGrid::EstimateBoundEffects() {
  if (out.status != SolveStatus::kConverged) return;
  const GaitProblem& p = out.problem;
  const bool force_active = ForceBoundActive(out);
  const bool stance_active = StanceBoundActive(out);
  std::vector<std::pair<std::optional<BoundEffect>*, GaitProblem>> relaxed;
  if (force_active) {
    GaitProblem q = p;
    q.force_max = 10 * p.force_max;
    out.force_bound = BoundEffect{p.force_max, q.force_max, 0, false};
    relaxed.emplace_back(&out.force_bound, q);
  }
  if (stance_active) {
    GaitProblem q = p;
    q.min_stance = 0.5 * p.min_stance;
    out.stance_bound = BoundEffect{p.min_stance, q.min_stance, 0, false};
    relaxed.emplace_back(&out.stance_bound, q);
  }
  if (!options.estimate_bound_effects || relaxed.empty()) return;
  const StartPoint from = FromSolve(p, out.solves[out.solve_index]);
  const int count = static_cast<int>(relaxed.size());
  std::vector<std::vector<SolveRecord>> records(count);
  std::vector<char> converged(count, 0);
  ParallelFor(count, options.jobs, [&](int k) {
    converged[k] =
        SolveAndRecord(relaxed[k].second, from, StartKind::kRelaxedBound, 0, 1, continuation, records[k]);
  });
  for (int k = 0; k < count; ++k) {
    for (SolveRecord& r : records[k]) out.solves.push_back(std::move(r));
    if (!converged[k]) continue;
    BoundEffect& e = **relaxed[k].first;
    e.cost_change = base.free_step ? out.solves[out.solve_index].objective - out.solves.back().objective
                                   : out.trajectory.cost - out.solves.back().cost;
    e.resolved = true;
  }
}

}  // namespace gaitopt
