// One solve of the transcribed problem from one start: the options, the record and its judged
// status, the paper's SLSQP (NLopt) and the interface of any other NLP solver (solvers/ipopt/).
// Thread safety: SolveFrom and SolveFromMultipleShooting are reentrant (each builds its own
// transcription); an ExternalSolver's solve must be too.
#ifndef GAITOPT_SOLVERS_SOLVE_H_
#define GAITOPT_SOLVERS_SOLVE_H_

#include <Eigen/Core>
#include <atomic>
#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "model/problem.h"
#include "util/interrupt.h"

namespace gaitopt {

// Outcome of one NLopt solve.
enum class SolveStatus { kConverged, kInfeasible, kFailed };
const char* SolveStatusName(SolveStatus status);
std::optional<SolveStatus> ParseSolveStatus(const std::string& name);

// kFinest: a coarser grid solved again from the finest grid's solution (Optimize).
// kRelaxedBound: the finest grid solved again with an active bound relaxed, from its solution.
// kFixedStep: with the free step, the fixed step's optimum at the analytic D* (SeedFromFixedStep).
// kSpringMass: with a series tendon, the spring-mass gait of zero muscle work (docs/tendon.md).
enum class StartKind {
  kWalking,
  kRunning,
  kPendular,
  kRandom,
  kWarm,
  kNeighbour,
  kFinest,
  kRelaxedBound,
  kFixedStep,
  kSpringMass
};
const char* StartKindName(StartKind kind);

// A start point z on some grid of N intervals and, where it comes from a known motion (a pendulum
// arc, a solved gait), that motion's mass states at the N + 1 knots: the segment starts of
// multiple shooting. Without them the single shot of z is used, which over a long stance near the
// top of the pendulum drifts exponentially from the motion z was built from.
struct StartPoint {
  Eigen::VectorXd z;
  std::vector<MassState> knot_states;  // N + 1 states, or empty
  // A gait judged on its segment starts (SolveRecord::segment_starts), or one Optimize solved by
  // multiple shooting: its single shot misses the tolerance, so Optimize solves from it by multiple
  // shooting straight away.
  bool single_shot_misses = false;
  // With the free step, D of the start (0: the problem's step_length).
  double step_length = 0;
};

// `problem` with the start's D as its step_length where the step is free and the start has one.
GaitProblem AtStart(const GaitProblem& problem, const StartPoint& start);

struct SolveOptions;
struct SolveRecord;

// An NLP solver other than the paper's SLSQP for the solves of Optimize, supplied by a library that
// links one (solvers/ipopt/: IpoptSolver). optimize/ knows only this interface.
struct ExternalSolver {
  std::string name;  // recorded in every SolveRecord and gait file, e.g. "ipopt"
  // Its settings, recorded in the gait file's provenance.
  std::vector<std::pair<std::string, double>> settings;
  // Options a user set by the solver's own names and values (`--ipopt-option`), also recorded.
  std::vector<std::pair<std::string, std::string>> user_options;
  // One solve of `problem` from `start`; `from_solved_gait` where the start is a solved gait of the
  // same (V, D) on another grid (a warm start). The record is judged as SolveFrom's: converged only
  // where the gait it holds meets options.feasibility_tol by our own integration.
  std::function<SolveRecord(const GaitProblem& problem, const StartPoint& start, bool from_solved_gait,
                            const SolveOptions& options)>
      solve;
};

// Options of the multi-start, multi-grid solve.
struct SolveOptions {
  std::vector<int> intervals = {8, 16, 32};  // grid sizes N, solved in increasing order
  int starts = 4;                 // K seeded starts per grid: walking-, running-, pendular-like, then random
  std::uint64_t seed = 1;         // seed of the random starts
  double feasibility_tol = 1e-7;  // max violation above which a result is labelled infeasible
  int max_evaluations = 0;        // per solve; 0 means 300 + 40 N, on a slope 4 (300 + 40 N)
  double ftol_rel = 1e-10;
  double xtol_rel = 1e-10;
  // Seeded and extra starts on the coarsest grid only (false), the finer grids then continuing
  // each basin from its own solution on the grid before (a continuation in N, as the map's chains);
  // or on every grid of `intervals` (true), where the paper's variety of guesses is solved again.
  bool starts_on_every_grid = false;
  // Basins (Optimize): at most max_basins chains of warm starts continued at once; on each grid of
  // `intervals` those within basin_margin (relative) of the grid's cheapest C are kept.
  int max_basins = 3;
  double basin_margin = 0.25;
  // An active force or stance bound of the reported gait has its effect on C estimated by one more
  // solve of the finest grid with the bound relaxed (F_max x 10, epsilon / 2).
  bool estimate_bound_effects = true;
  // The force variables scaled to move the continuity residual as much as the states do (T10).
  // Optimize sets it for the solves that continue from a solved gait, where it halves the time of
  // a fine-grid solve; from a guess, the unscaled problem picks its basin better.
  bool equilibrate_forces = false;
  // Refinement (docs/transcription.md, T9): while the linear and quadratic extrapolations of C
  // disagree by more than refine_tol (relative), or the finest C is still 1.5 C_inf or more, or
  // C_inf lies below the least-work collisional gait by more than refine_tol, a grid twice the
  // finest is added, started from the finest solution, up to max_intervals. 0: the grids
  // of `intervals` only.
  double refine_tol = 0;
  int max_intervals = 64;
  // Further starts, e.g. a solved neighbour's, of any grid; resampled, and used on the grids that
  // get the seeded starts.
  std::vector<StartPoint> extra_starts;
  // A start that does not converge is tried again through multiple shooting, then polished by the
  // paper's single shooting: with the smallest divisor of N that is at least this many segments and
  // at least half the step period D/V (segments of at most two pendulum e-folding times). 1: never.
  int shooting_segments = 8;
  // Threads for the independent solves of Optimize: the starts of one grid, and the coarser grids
  // solved again from the finest. 0: all cores. The result does not depend on it, bit for bit
  // (apart from the solves' seconds): each solve has its own transcription, and the records keep
  // the order of the starts.
  int jobs = 1;
  // Set from any thread (a Ctrl-C handler, a Python caller) to abandon the work: every solve stops
  // at its next evaluation and Optimize throws Interrupted. Null: never stopped.
  const std::atomic<bool>* stop = nullptr;
  // The solver of every solve; null: the paper's SLSQP. A start it does not converge from is solved
  // by SLSQP as before (single, then multiple shooting) on grids of at most
  // slsqp_fallback_max_intervals intervals, where SLSQP's dense algebra is affordable.
  std::shared_ptr<const ExternalSolver> solver;
  int slsqp_fallback_max_intervals = 64;
};

// Record of one solve: one grid, one start.
struct SolveRecord {
  int intervals = 0;
  int segments = 1;  // 1: the paper's single shooting; > 1: multiple shooting, then single
  StartKind start = StartKind::kRandom;
  int start_index = 0;
  SolveStatus status = SolveStatus::kFailed;
  std::string solver = "slsqp";  // "slsqp", or the ExternalSolver's name
  std::string solver_result;     // the solver's own result code, or the exception text
  double cost = 0;               // exact C at the returned point
  // D of the gait: the problem's, or, with the free step, the solver's.
  double step_length = 0;
  // Exact C_w + C_swing(D) at the returned point: the objective; what a free-step solve ranks by.
  double objective = 0;
  double smoothed_cost = 0;  // the objective NLopt minimised
  double max_violation = 0;
  // SLSQP: objective evaluations (iterations plus line-search trials); IPOPT: its iterations.
  int evaluations = 0;
  double seconds = 0;
  Eigen::VectorXd z;
  // Empty, or the segment starts the gait was judged with (the multiple-shooting point, where the
  // single shot of z cannot reach the tolerance): then z with these restarts is the gait.
  std::vector<MassState> segment_starts;
};

// The one judge of a solve's outcome, whatever the solver (docs/transcription.md, "Statuses"):
// failed where the solver did not terminate (it stopped on a budget, an error, or a stall it cannot
// vouch for) or the point's exact cost or violation is not finite; else infeasible where the point
// violates the constraints or bounds by more than feasibility_tol, by our own integration; else
// converged. So a point both unterminated and infeasible is failed under every solver.
SolveStatus JudgeSolve(bool terminated, double cost, double max_violation, double feasibility_tol);

// One SLSQP solve from z0 on problem's grid.
SolveRecord SolveFrom(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z0,
                      const SolveOptions& options);
// SLSQP on the multiple-shooting variant with `segments` segments from `start` (segment states from
// its knot states, else from its single shot), then on the paper's transcription from the result;
// judged as the latter.
SolveRecord SolveFromMultipleShooting(const GaitProblem& problem, const StartPoint& start, int segments,
                                      const SolveOptions& options);

}  // namespace gaitopt

#endif  // GAITOPT_SOLVERS_SOLVE_H_
