// The paper's Methods around the solver: seeded starts, their basins continued over a sequence of
// grids, refinement, Richardson extrapolation in 1/n, the answer and its warnings.
// Thread safety: Optimize is reentrant; it runs its independent solves on options.jobs threads.
#ifndef GAITOPT_OPTIMIZE_OPTIMIZE_H_
#define GAITOPT_OPTIMIZE_OPTIMIZE_H_

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "analytic/spring_mass.h"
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

// "The answer" of a multi-grid solve, one number for every output (CLI, report, video, map, README),
// decided once from the reported gait's series of converged grids by the rules of
// docs/optimizing.md, "The answer and its error": the quadratic C_inf where the series is monotone,
// of an order in [0.5, 2] and extrapolates below the finest C; else a fallback (the linear C_inf,
// or C of the finest grid), each fallback named in `fallbacks`, one sentence each.
struct CostAnswer {
  double value = 0;
  const char* source = "";  // "C_inf (quadratic)", "C_inf (linear)" or "C (finest grid)"
  // A bound of |value - C(N -> infinity)|; empty only where one grid converged (nothing to
  // estimate it from: `fallbacks` says so) or the solve did not converge.
  std::optional<double> estimated_error;
  // Why the answer is not the plain quadratic C_inf, or why its error is larger: one sentence each,
  // naming what to change. Part of OptimizeWarnings.
  std::vector<std::string> fallbacks;
};

// An active bound of the problem (F_max, or the least stance time epsilon) and its effect on C.
struct BoundEffect {
  double bound = 0;        // the bound in force (F_max or epsilon)
  double relaxed = 0;      // the relaxed bound of the re-solve
  double cost_change = 0;  // C at `bound` minus C at `relaxed`, on the finest grid
  bool resolved = false;   // the re-solve converged; cost_change is meaningful only then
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
  // Set where the reported gait touches F_max or has tau_s at epsilon (EstimateBoundEffects): the
  // effect of the bound on C by a re-solve at a relaxed bound, finest grid (`resolved` false where
  // that was not estimated or did not converge).
  std::optional<BoundEffect> force_bound, stance_bound;
  // The answer and its error, decided once (DecideAnswer); empty until then.
  std::optional<CostAnswer> answer, answer_weighted;
  // With the free step, the answer of the objective C_w + C_swing by the same rules, through the
  // same grids, each at the D it found (the quantity the basins are ranked by); else empty.
  std::optional<CostAnswer> answer_objective;
  // With the free step, FreeStepLimit of the problem (the seeded starts' D, the answer's check).
  std::optional<FreeStepGaits> free_step_analytic;
  // With a series tendon (level ground, fixed step): the spring-mass gait of zero muscle work at
  // (V, D, k) (analytic/spring_mass.h), also one more seeded start; none where none is found.
  std::optional<SpringMassGait> spring_mass;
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

// Seeded starts on the coarsest grid of options.intervals (on each, with starts_on_every_grid),
// each basin they reach continued onto the finer grids by warm starts from its own solution, the
// contending basins refined, the least answer's basin reported with its Richardson extrapolation in
// 1/n, an active bound's effect estimated, and the answer decided (docs/optimizing.md, "Basins").
// `base` gives V, D and the bounds. Throws std::invalid_argument for grids that do not increase.
OptimizeResult Optimize(const GaitProblem& base, const SolveOptions& options);

// Richardson extrapolation of C(n) to 1/n -> 0, fitting C_inf + sum_k a_k n^-k through the last
// `order + 1` points (order 1: linear, 2: quadratic). n is each grid's GaitProblem::grid_size(),
// tau_s / h, which is N on the paper's even grid.
double ExtrapolateCost(const std::vector<double>& grid_sizes, const std::vector<double>& costs, int order);

// The inputs of AnswerFromSeries: the converged grids of the reported gait, ascending.
struct AnswerInputs {
  std::vector<double> sizes;  // GaitProblem::grid_size() of each converged grid, increasing
  std::vector<double> costs;  // each grid's best C (or C_w), same length
  std::vector<int> knots;     // each grid's N, for the sentences; empty: named by `sizes`
  // The paper's even grid (end refinement 0), whose C(N) is not a polynomial in 1/N: the
  // quadratic C_inf's error there reaches a larger part of the extrapolation.
  bool even_grid = false;
  double finest_cost = 0;  // the reported gait's C: costs.back() where the finest converged
  // The series begins after the coarsest grid solved (a basin found late, Optimize's retried
  // pendular start): kCorrectionFraction was measured on series from the coarsest grid on.
  bool late_series = false;
  // The bounds found active on the reported gait, and their effect where it was estimated.
  struct ActiveBound {
    const char* flag = "";  // "--force-max" or "--min-stance"
    double bound = 0;       // its value
    double reached = 0;     // the reported gait's peak force or stance time
    std::optional<BoundEffect> effect;
  };
  std::optional<ActiveBound> force_bound, stance_bound;
  const char* quantity = "C";  // "C" or "C_w", in the sentences
};
// The rules of docs/optimizing.md, "The answer and its error". Pure.
CostAnswer AnswerFromSeries(const AnswerInputs& in);
// The answer of three numbers alone (C of the finest grid and its two fits), for a file that holds
// only those (the map's cells): the quadratic C_inf with |quadratic - linear| as its error, the
// linear with |C - linear|, or C with none, each only while it lies at or below C. Without the
// series it cannot check monotony or the order; OptimizeResult's answer does.
CostAnswer AnswerCost(double finest_cost, std::optional<double> cost_extrapolated,
                      std::optional<double> cost_extrapolated_quadratic);
// The answer of a finished multi-grid solve: result.answer where DecideAnswer has stored it, else
// decided now.
CostAnswer AnswerCost(const OptimizeResult& result);
// The same for C_w (S2c) through the same grids; AnswerCost where the problem is unweighted.
CostAnswer AnswerCostWeighted(const OptimizeResult& result);
// The answer of the objective C_w + C_swing: with the free step its own series' (answer_objective),
// else C_w's answer plus the swing cost of the fixed D, exact.
double AnswerObjective(const OptimizeResult& result);
// Decides result.answer and result.answer_weighted from its series and bounds (Optimize's last
// stage; callable again after force_bound or stance_bound are filled).
void DecideAnswer(OptimizeResult& result);
// Whether the reported gait of `result` lies on its force bound (peak force >= (1 - 1e-5) F_max)
// or its stance bound (tau_s within 1e-9 of epsilon).
bool ForceBoundActive(const OptimizeResult& result);
bool StanceBoundActive(const OptimizeResult& result);
// With the free step, each collisional gait's best D and its objective at p's V, G, weights and
// swing cost in p's step bounds (FreeStepCollisional with c / (B1 + B2), since
// C_w = (B1 + B2) C - B2 sin G): each choice's `cost` is the objective C_w + C_swing, its
// `cost_work` C. None without the free step, or where no gait lies in the step range.
std::optional<FreeStepGaits> FreeStepLimit(const GaitProblem& p);

// With the free step, whether the D of p (a result's) lies on its lower or upper bound (within 1e-6,
// relative): a swing cost too small (or large) to choose a step inside the range.
bool StepOnLowerBound(const GaitProblem& p);
bool StepOnUpperBound(const GaitProblem& p);

// The requested external solver's (IPOPT's) failures that SLSQP took over: one sentence naming the
// grids and the count of solves that fell back, and whether the reported solve is SLSQP's; empty
// where no grid's best solve nor the reported one is SLSQP's.
std::optional<std::string> SolverFallbackSentence(const OptimizeResult& result);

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
