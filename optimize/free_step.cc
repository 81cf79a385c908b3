// The free step's own stages of Optimize (docs/swing-cost.md, "The free step"): the analytic free
// step that seeds it, and a start from the fixed step where the seeded starts missed a gait.
#include <cmath>
#include <optional>
#include <utility>
#include <vector>

#include "model/trajectory.h"
#include "optimize/multigrid.h"
#include "optimize/optimize.h"
#include "util/parallel.h"

namespace gaitopt {

std::optional<FreeStepGaits> FreeStepLimit(const GaitProblem& p) {
  // The rigid leg's collisional gaits: not the limit of a series tendon's muscle work.
  if (!p.free_step || !p.rigid_tendon()) return std::nullopt;
  const double b1 = p.positive_work_weight, b2 = p.negative_work_weight;
  FreeStepGaits gaits;
  try {
    gaits = FreeStepCollisional(p.speed, p.slope, p.swing_cost / (b1 + b2), p.swing_exponent, p.step_min,
                                p.step_max);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
  // C + C_swing / (B1 + B2) at D* is the objective over B1 + B2, less the constant B2 sin G.
  const auto objective = [&](FreeStepChoice& c) {
    c.cost_swing = SwingCostPerDistance(p.speed, c.step_length, p.swing_cost, p.swing_exponent);
    c.cost = (b1 + b2) * c.cost_work - b2 * std::sin(p.slope) + c.cost_swing;
  };
  objective(gaits.optimum);
  for (auto* g : {&gaits.walking, &gaits.impulsive_running, &gaits.pendular_running}) {
    if (*g) objective(**g);
  }
  return gaits;
}

void MultiGrid::SeedFromFixedStep() {
  if (!base.free_step || !step_guesses) return;
  const FreeStepChoice& target = step_guesses->optimum;
  RankBasins();
  for (const Basin& b : out.basins) {
    if (b.per_grid.back() >= 0 && b.gait == target.gait) return;
  }
  // The fixed step at the analytic D*, by the whole multi-grid solve (its starts and its retry of
  // the pendular start), for the grids below.
  GaitProblem fixed_base = AtStepLength(base, target.step_length);
  SolveOptions fixed_options = options;
  fixed_options.estimate_bound_effects = false;
  const OptimizeResult fixed = Optimize(fixed_base, fixed_options);
  if (fixed.status != SolveStatus::kConverged || fixed.features.label != target.gait) return;
  // Each grid of this solve that the fixed step's reported gait has, started from it with D free.
  std::vector<int> from(grids.size(), -1);
  for (size_t g = 0; g < grids.size(); ++g) {
    for (size_t k = 0; k < fixed.best_per_grid.size(); ++k) {
      if (fixed.options.intervals[k] == grids[g] && fixed.best_per_grid[k] >= 0)
        from[g] = fixed.best_per_grid[k];
    }
  }
  const int count = static_cast<int>(grids.size());
  std::vector<std::vector<SolveRecord>> records(count);
  std::vector<char> converged(count, 0);
  ParallelFor(count, options.jobs, [&](int g) {
    if (from[g] < 0) return;
    const SolveRecord& solve = fixed.solves[from[g]];
    StartPoint start = FromSolve(AtSolve(fixed_base, solve), solve);
    start.step_length = target.step_length;
    converged[g] =
        SolveAndRecord(OnGrid(grids[g]), start, StartKind::kFixedStep, 0, 1, continuation, records[g]);
  });
  // A basin of the target's gait on the grids where the continuation kept it.
  Basin fresh;
  fresh.per_grid.assign(grids.size(), -1);
  for (int g = 0; g < count; ++g) {
    for (SolveRecord& r : records[g]) out.solves.push_back(std::move(r));
    if (!converged[g]) continue;
    const SolveRecord& last = out.solves.back();
    const GaitProblem p = AtSolve(base, last);
    if (ClassifyGait(p, EvaluateGait(p, last.z, last.segment_starts)).label != target.gait) continue;
    fresh.per_grid[g] = static_cast<int>(out.solves.size()) - 1;
    fresh.landed.push_back(fresh.per_grid[g]);
  }
  if (fresh.per_grid.back() >= 0) out.basins.push_back(std::move(fresh));
}

}  // namespace gaitopt
