// The paper's Methods around the solver: seeded starts, multi-start over a sequence of grids,
// refinement, Richardson extrapolation in 1/n, the answer and its warnings.
// Thread safety: Optimize is reentrant; it runs its independent solves on options.jobs threads.
#ifndef GAITOPT_OPTIMIZE_OPTIMIZE_H_
#define GAITOPT_OPTIMIZE_OPTIMIZE_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "model/problem.h"
#include "model/trajectory.h"
#include "optimize/classify.h"
#include "solvers/solve.h"

namespace gaitopt {

// One basin of the multi-start (docs/optimizing.md, "Basins"): a chain of solves, one per grid,
// each warm-started from the one before, with the seeded starts that converged into it. Two
// converged solves of one grid are one basin where their labels agree and their costs agree to
// 1e-6 (relative).
struct Basin {
  std::vector<int> per_grid;  // index into OptimizeResult::solves per grid of options.intervals; -1: none
  std::vector<int> landed;    // indices into solves of the seeded solves that converged into it
  bool live = true;           // still continued onto finer grids
  GaitLabel gait = GaitLabel::kOther;  // of its finest solve
  int finest = -1;                     // index into solves of its finest solve
  double cost = 0;                     // C of its finest solve
  // The extrapolation of its series by AnswerCost's rule, by which basins are ranked.
  double answer = 0;
};

// An active bound of the finite problem and its estimated effect on C: one more solve of the
// finest grid with the bound relaxed, warm-started from the reported gait.
struct BoundEffect {
  double bound = 0;        // F_max [body weights] or epsilon [sqrt(l_max / g)]
  double relaxed = 0;      // the bound of the second solve
  double cost_change = 0;  // C at the bound minus C at the relaxed bound, finest grid
  bool resolved = false;   // the second solve converged (else cost_change is 0 and unknown)
};

// Result of the whole multi-grid solve.
struct OptimizeResult {
  GaitProblem problem;  // at the finest grid
  SolveOptions options;
  std::vector<SolveRecord> solves;  // every start on every grid
  std::vector<Basin> basins;        // every basin found, in order of discovery
  int basin = -1;                   // the reported one: the least answer among those on the finest grid
  std::vector<int> best_per_grid;   // the reported basin's solve per grid (Basin::per_grid)
  int solve_index = -1;             // index into solves of the reported solve (finest grid)
  SolveStatus status = SolveStatus::kFailed;  // of the reported solve
  Eigen::VectorXd z;                          // the reported solve's point
  std::vector<MassState> segment_starts;      // the reported solve's, usually empty
  GaitTrajectory trajectory;                  // of z with segment_starts
  GaitFeatures features;
  double max_violation = 0;
  std::optional<double> cost_extrapolated;            // linear fit C = C_inf + a/N on the two finest
  std::optional<double> cost_extrapolated_quadratic;  // C = C_inf + a/N + b/N^2 on the three finest
  // The same fits of C_w (S2c) through the same grids; C's at the paper's weights (1, 0).
  std::optional<double> cost_weighted_extrapolated;
  std::optional<double> cost_weighted_extrapolated_quadratic;
  // p of C = C_inf + a N^-p through the three finest grids: about 1 where the extrapolation in 1/N
  // can be trusted (docs/transcription.md, "Starts, grids and extrapolation", T8).
  std::optional<double> observed_order;
  // Set where the reported gait touches F_max (peak force within 1e-6 of it) or has tau_s at epsilon.
  std::optional<BoundEffect> force_bound;
  std::optional<BoundEffect> stance_bound;
  double seconds = 0;
};

// Start points for a grid of N intervals. The walking- and pendular-like starts follow a pendulum
// arc and carry its knot states; the running-like and random starts are decision vectors only.
StartPoint WalkingStart(const GaitProblem& problem);
StartPoint PendularStart(const GaitProblem& problem);
Eigen::VectorXd RunningStart(const GaitProblem& problem);
Eigen::VectorXd RandomStart(const GaitProblem& problem, std::uint64_t seed, int index);
// Resamples z from its grid (of the same end refinement) onto `problem`'s grid, interpolating the
// piecewise-linear force in time.
Eigen::VectorXd ResampleDecision(const Eigen::Ref<const Eigen::VectorXd>& z, const GaitProblem& problem);
// Resamples a start onto `problem`'s grid: z as ResampleDecision, the knot states by cubic Hermite
// interpolation in time.
StartPoint ResampleStart(const StartPoint& start, const GaitProblem& problem);
// A solved gait z of `problem` (with its segment starts, if any) as a start, with the knot states
// of its exact integration.
StartPoint SolvedStart(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                       const std::vector<MassState>& segment_starts = {});

// Multi-start on each grid of options.intervals, each grid also warm-started from the previous
// grid's best, then Richardson extrapolation in 1/N. `base` gives V, D and the bounds.
OptimizeResult Optimize(const GaitProblem& base, const SolveOptions& options);

// Richardson extrapolation of C(n) to 1/n -> 0, fitting C_inf + sum_k a_k n^-k through the last
// `order + 1` points (order 1: linear, 2: quadratic). n is each grid's GaitProblem::grid_size(),
// tau_s / h, which is N on the paper's even grid.
double ExtrapolateCost(const std::vector<double>& grid_sizes, const std::vector<double>& costs, int order);

// "The answer" of a multi-grid solve, one number for every output (CLI, report, video, README):
// the quadratic C_inf where three grids converged, else the linear C_inf, else C of the finest
// grid. Its estimated error is |quadratic - linear| C_inf where both exist (the refinement's own
// test, T9), else empty.
struct CostAnswer {
  double value = 0;
  const char* source = "";  // "C_inf (quadratic)", "C_inf (linear)" or "C (finest grid)"
  std::optional<double> estimated_error;
};
CostAnswer AnswerCost(double finest_cost, std::optional<double> cost_extrapolated,
                      std::optional<double> cost_extrapolated_quadratic);
// The answer of a finished multi-grid solve (C of its finest grid, its C_inf fits).
CostAnswer AnswerCost(const OptimizeResult& result);

// What a user must read before trusting the answer of `result`, one sentence each; empty where
// there is nothing to say or the solve did not converge. (1) The answer lies below the optimal
// collisional gait's cost (CollisionalGaits::optimal_cost, the least cost of any compression-only
// gait as N -> infinity; docs/collisional.md) by more than its estimated error (0 where it has
// none), beyond a rounding margin of 1e-9 relative; not checked with leg tension allowed
// (F_min < 0), where cheaper gaits exist, nor below V ~ D/30, where the collisional optimum has no
// closed form here. (2) Refinement was asked for (refine_tol > 0) and stopped with the estimated
// error still above refine_tol (relative).
std::vector<std::string> OptimizeWarnings(const OptimizeResult& result);

// Observed order of convergence through the last three points (n1 < n2 < n3, grid sizes as in
// ExtrapolateCost): the p for which C = C_inf + a n^-p fits them, the root of
// (n1^-p - n2^-p) / (n2^-p - n3^-p) = (C1 - C2) / (C2 - C3) in [1/16, 16]. Empty where C(n) is not
// monotone on them, changes by less than 1e-9 (relative) across them, or no such p exists.
std::optional<double> ObservedOrder(const std::vector<double>& grid_sizes, const std::vector<double>& costs);

}  // namespace gaitopt

#endif  // GAITOPT_OPTIMIZE_OPTIMIZE_H_
