// Private to optimize/: the state of one multi-grid solve (Optimize) and its stages, shared by
// multistart.cc (the driver, the report), basins.cc (the starts of a grid and their basins) and
// refine.cc (refinement, the coarser grids again, the bounds' effects).
#ifndef GAITOPT_OPTIMIZE_MULTIGRID_H_
#define GAITOPT_OPTIMIZE_MULTIGRID_H_

#include <optional>
#include <utility>
#include <vector>

#include "analytic/collisional.h"
#include "optimize/optimize.h"

namespace gaitopt {

// Solves p from `start` by options' solver, by the paper's single shooting where that does not
// converge (or none is set), then through multiple shooting. Appends every solve to `solves`, the
// first as `index`, the multiple shooting as `retry_index`. True if the last converged.
bool SolveAndRecord(const GaitProblem& p, const StartPoint& start, StartKind kind, int index, int retry_index,
                    const SolveOptions& options, std::vector<SolveRecord>& solves);

// A solved gait of `problem` as a start (SolvedStart), solved from by multiple shooting straight
// away where it came through multiple shooting; with the free step, at the D it found.
StartPoint FromSolve(const GaitProblem& problem, const SolveRecord& solve);
// `problem` on the solve's grid at the solve's D (the free step's as found), for its gait.
GaitProblem AtSolve(const GaitProblem& problem, const SolveRecord& solve);
// What basins are ranked and compared by: C, or with the free step the objective C_w + C_swing(D)
// (at a fixed D the two order gaits alike).
double Ranked(const GaitProblem& problem, const SolveRecord& solve);

struct MultiGrid {
  const GaitProblem& base;
  const SolveOptions& options;
  SolveOptions continuation;  // for the solves that continue from a solved gait of the same (V, D)
  OptimizeResult out;
  std::vector<int> grids;  // solved so far, increasing: those of options.intervals, then refinement's
  // The seeded starts (their index k) to solve again (RetryFailedStarts), and the grid (an index
  // into grids) on which they were; none: -1.
  std::vector<int> failed_starts;
  size_t retry_grid = static_cast<size_t>(-1);
  // With the free step, each collisional gait's analytic best D at (V, G): the seeded starts' D.
  std::optional<FreeStepGaits> step_guesses;

  MultiGrid(const GaitProblem& b, const SolveOptions& o) : base(b), options(o), continuation(o) {
    continuation.equilibrate_forces = true;
    out.problem = b;  // until ReportFinest: what the basins' comparisons read the free step from
  }
  // With a series tendon the leg's W+ / D on b's finest grid, the refinement's floor of its error
  // scale (a spring-mass gait's muscle cost is near 0); 0 for the rigid leg.
  double LegWorkScale(const Basin& b) const;
  GaitProblem OnGrid(int intervals) const {
    GaitProblem p = base;
    p.intervals = intervals;
    return p;
  }

  // basins.cc: grid g's starts (seeded, and each live basin's warm start), solved in parallel and
  // sorted into basins; then the basins that can no longer be the cheapest are dropped.
  void SolveGrid(size_t g);
  // Near the pendular/impulsive boundary the pendular run is a basin only where its
  // discretisation error is below its small gap to the impulsive run (3.6e-3 at (1.01, 0.65):
  // N = 64), and on the coarser grids the cold solves from the pendular start stall. So where the
  // external solver did not converge from the pendular start on the coarsest grid, and refinement
  // may go so far, the grid twice the finest is added before refinement, with that start solved
  // again on it (by the external solver alone) beside the basins' warm starts; a basin it founds
  // is refined like any other (docs/optimizing.md, "Basins").
  void RetryFailedStarts();
  // free_step.cc. With the free step, where no basin on the finest grid has the analytic free
  // step's optimal gait (near a gait boundary, where the gaits' objectives lie close and the coarse
  // grids' discretisation error moves one basin past the other): the fixed-step multi-grid solve at
  // the analytic D*, and from its gait on each grid a free-step solve; the grids on which that keeps
  // the gait found a basin, refined like any other.
  void SeedFromFixedStep();
  // The converged grids of basin b, their grid sizes tau_s / h and what it is ranked by (Ranked);
  // with `cost`, their C whatever the step.
  std::pair<std::vector<double>, std::vector<double>> Series(const Basin& b, bool cost = false) const;
  // Each basin's finest solve, label, cost and ranking answer; out.basin the cheapest answer's.
  void RankBasins();
  // The basins still worth a finer grid: live, converged on the finest grid, and with an answer
  // below every live basin's finest C (each finite grid's C bounds its own limit from above).
  std::vector<int> Contenders() const;

  // refine.cc
  void Refine();
  void ResolveCoarserFromFinest();
  void EstimateBoundEffects();

  // multistart.cc
  void ReportFinest();
  void Extrapolate();
};

}  // namespace gaitopt

#endif  // GAITOPT_OPTIMIZE_MULTIGRID_H_
