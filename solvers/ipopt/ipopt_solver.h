// IPOPT (interior point, sparse MUMPS factorisation) on the sparse multiple-shooting transcription
// of the paper's problem, beside the paper's SLSQP path of solvers/slsqp.cc.
#ifndef GAITOPT_SOLVERS_IPOPT_IPOPT_SOLVER_H_
#define GAITOPT_SOLVERS_IPOPT_IPOPT_SOLVER_H_

#include <Eigen/Core>
#include <limits>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "solvers/solve.h"

namespace gaitopt {

// IPOPT's settings; the defaults are those that made the solves converge in the prototype
// (docs: measured-facts, "IPOPT on a multiple-shooting form").
struct IpoptOptions {
  // C ~ 0.02 against ~2N barrier terms: unscaled, the solves detour through impulsive running.
  double obj_scaling_factor = 1000.0;
  // A small fixed initial barrier with the monotone (Fiacco-McCormick) strategy.
  double mu_init = 1e-5;
  // Cold starts: IPOPT's bound_push and bound_frac. The walking and pendular starts have tau_s on
  // its upper bound D/V (no flight) and forces on F_min; the default 1e-2 moves them off by 1 %,
  // and then the solves at (0.5, 0.5) took 47-55 iterations at N = 32-128 instead of 13-27.
  double bound_push = 1e-6;
  // IPOPT's scaled NLP error. With obj_scaling_factor 1000 this is 1e-11 in the unscaled
  // gradient of the Lagrangian: 1e-10 asked for more than the Hessian of differences resolves,
  // and the warm chain at (0.5, 0.5), m = 2, took 77 iterations at N = 256 instead of 31.
  double tol = 1e-8;
  double constr_viol_tol = 1e-11;  // unscaled constraint violation
  int max_iter = 500;
  // From a guess (a cold start), each stage stops at this many iterations instead: a guess that
  // IPOPT has not brought home by then is better left to the other starts, the SLSQP fallback and
  // the other solver (in the slow corner such starts took 350-1000 iterations, 9-16 s at N = 8,
  // and found no basin the walking start had not found in 43).
  int cold_max_iter = 150;
  // MUMPS's workspace margin over its own estimate, in percent (IPOPT's default 1000): MUMPS
  // allocates and clears the workspace at every factorisation, 3-35 % of a cold solve at N = 8-32
  // (docs/transcription.md, "Where a solve's time goes"). IPOPT enlarges it and factorises again
  // where MUMPS reports it too small.
  int mumps_mem_percent = 10;
  // From a solved gait (a coarser grid's, resampled): pushes of 1e-9 off the bounds and mu_init
  // 1e-9, so that tau_s stays on an active upper bound (no flight); they hurt cold starts.
  bool warm_start = false;
  double warm_mu_init = 1e-9;
  double warm_bound_push = 1e-9;  // bound_push, bound_frac, slack_bound_push, slack_bound_frac
  // Warm starts whose stance is shorter than this fraction of the step period (tau_s V/D) give
  // IPOPT their forces in units of their mean over the stance, F tau_s V/D (user-scaling; the
  // objective and constraints scaled by IPOPT's gradient rule as before): impulsive gaits, whose
  // forces of 1e3-1e5 body weights otherwise let IPOPT's inertia correction take steps of that size
  // (docs/transcription.md, "Warm starts of impulsive gaits"). 0: never.
  double warm_force_scaling_below = 0.1;
  int print_level = 0;
  // Where IPOPT's line search stalls (Restoration_Failed, Search_Direction_Becomes_Too_Small,
  // Error_In_Step_Computation) or it stops at its loose "acceptable" level
  // (Solved_To_Acceptable_Level; such a point was 3e-5 off in C at (0.1, 1.0)), its last point is
  // converged if our own KKT residuals there (unscaled) are within these, which is the noise floor
  // of the integration at the fine end-refined grids (docs/transcription.md, "IPOPT's stalls at
  // the noise floor"); the constraints within constr_viol_tol.
  double stall_stationarity_tol = 1e-9;
  double stall_complementarity_tol = 1e-11;
  // Or, stationary in the sense that the Newton step of the quadratic model on the active set
  // predicts a decrease of C below this fraction of C (KktResiduals::newton_decrease).
  double stall_decrease_tol = 1e-10;
  // Else it restarts from that point with the warm settings, up to this many times, within the
  // first run's max_iter: the restarts get what it left.
  int restarts_when_stalled = 3;
  // Further IPOPT options by name and value (IPOPT's own names, e.g. {"max_iter", "1000"}), set after
  // ours so that they override them; each must pass CheckIpoptOption.
  std::vector<std::pair<std::string, std::string>> extra;
  // Continuation in the smoothing width: where the problem's delta is below this fraction of c h
  // (T4: below V = 0.39 with V_s = 0.7), it is solved first with delta = c h and then, warm, with its
  // own (docs/transcription.md, "Continuation in the smoothing width"). 0: never.
  double smoothing_continuation_ratio = 0.1;
  // Our own recheck: the single shot of the returned z must meet this (as SolveOptions).
  double feasibility_tol = 1e-7;
  // Not a setting: when set, IPOPT stops at its next iteration (SolveOptions::stop).
  const std::atomic<bool>* stop = nullptr;
};

// First-order optimality residuals at IPOPT's last point with its multipliers, in the unscaled
// problem (C per unit of each variable, and C itself for complementarity); infinite if unknown.
struct KktResiduals {
  double stationarity = std::numeric_limits<double>::infinity();
  double complementarity = std::numeric_limits<double>::infinity();
  double constraint_violation = std::numeric_limits<double>::infinity();  // constraints and bounds
  double cost = 0;                                                        // the (smoothed) objective there
  // The decrease of the cost its Newton step on the active set predicts (NaN: not computed, or the
  // quadratic model has no minimum there); computed only where a stalled solve needs the judgement.
  double newton_decrease = std::numeric_limits<double>::quiet_NaN();
};

// One IPOPT solve, judged as the paper's transcription judges an SLSQP result.
struct IpoptRecord {
  SolveStatus status = SolveStatus::kFailed;
  // IPOPT's ApplicationReturnStatus by name; an exception in our callbacks (the integrator) shows
  // as NonIpopt_Exception_Thrown.
  std::string ipopt_status;
  // Of all IPOPT runs of this solve: the continuation's stages, the restarts, and the direct solve
  // that follows a continuation which did not converge.
  int iterations = 0;
  int restarts = 0;                 // times IPOPT stalled and was restarted from its last point
  int continuation_iterations = 0;  // of the first solve at delta = c h, where there was one
  double smoothed_cost = 0;         // the objective IPOPT minimised (unscaled)
  double cost = 0;                  // exact C of EvaluateGait at z
  double step_length = 0;           // D: the problem's, or IPOPT's with the free step
  double objective = 0;             // exact C_w + C_swing(D) at z
  double max_violation = 0;         // Transcription::MaxViolation of z, the paper's single shot
  KktResiduals kkt;                 // at IPOPT's last point
  // IPOPT stalled, but at a point whose KKT residuals are within the stall tolerances.
  bool converged_within_noise = false;
  // A warm start solved with its forces scaled (IpoptOptions::warm_force_scaling_below), and
  // whether it ended at a force-scaled success that our KKT residuals did not confirm.
  bool force_scaled = false;
  bool success_not_trusted = false;
  double seconds = 0;                  // of all those runs
  Eigen::VectorXd z;                   // the paper's decision vector (DecisionLayout)
  std::vector<MassState> knot_states;  // IPOPT's knot states u_0..u_N
};

// Solves `problem` by IPOPT from `start` (its knot states, or the single shot of its z, give the
// initial knot states), through the wider smoothing first where options say so. Converged only where IPOPT
// reports Solve_Succeeded, or stalls at a point whose own KKT residuals are within the stall tolerances, and
// z's single shot meets options.feasibility_tol.
IpoptRecord SolveWithIpopt(const GaitProblem& problem, const StartPoint& start,
                           const IpoptOptions& options = {});

// IPOPT ended at an optimum of the multiple-shooting form: Solve_Succeeded, or a stall within the
// noise (IpoptRecord::converged_within_noise), whatever our recheck of z's single shot says.
bool SolvedByIpopt(const IpoptRecord& record);

// IPOPT as the solver of Optimize's solves (SolveOptions::solver), named "ipopt": each start solved
// by SolveWithIpopt, with the warm-start settings where the start is a solved gait of another grid.
// Where the single shot of IPOPT's z misses options.feasibility_tol but its knot states close the
// continuity to within it (a long, unstable stance), the gait is kept as z with the knot states
// as segment starts, as the paper path's multiple shooting does. Thread-safe: IPOPT and MUMPS
// (not thread-safe in 3.11.9) run under one process-wide lock that our callbacks release, so that
// the integration of concurrent solves runs in parallel.
std::shared_ptr<const ExternalSolver> IpoptSolver(const IpoptOptions& options = {});

// Empty if IPOPT has an option `name` that accepts `value` (a number, an integer or one of its
// strings, within its range); else a one-line reason naming both.
std::string CheckIpoptOption(const std::string& name, const std::string& value);

// The version of the IPOPT library this was built with, e.g. "3.11.9".
const char* IpoptVersion();

}  // namespace gaitopt

#endif  // GAITOPT_SOLVERS_IPOPT_IPOPT_SOLVER_H_
