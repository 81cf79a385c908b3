// IPOPT as Optimize's solver (SolveOptions::solver): each IPOPT result becomes a SolveRecord judged
// as the paper path judges SLSQP's, by our own integration of the gait it holds.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <string>

#include "model/trajectory.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "transcription/multiple_shooting.h"

namespace gaitopt {
namespace {

// Worst violation of the multiple-shooting constraints and bounds at w: continuity and
// periodicity |g|, leg lengths and bounds their positive part.
double ShootingViolation(const GaitProblem& problem, const Eigen::VectorXd& w) {
  MultipleShooting nlp(problem);
  Eigen::VectorXd z_lower, z_upper, g_lower, g_upper;
  nlp.Bounds(z_lower, z_upper, g_lower, g_upper);
  Eigen::VectorXd g(nlp.num_constraints());
  nlp.Constraints(w, g);
  double worst = 0;
  for (int i = 0; i < g.size(); ++i) {
    worst = std::max({worst, g_lower[i] - g[i], g[i] - g_upper[i]});
  }
  for (int i = 0; i < w.size(); ++i) worst = std::max({worst, z_lower[i] - w[i], w[i] - z_upper[i]});
  return std::isfinite(worst) ? worst : std::numeric_limits<double>::infinity();
}

SolveRecord SolveByIpopt(const GaitProblem& problem, const StartPoint& start, bool from_solved_gait,
                         const SolveOptions& options, const IpoptOptions& settings) {
  IpoptOptions o = settings;
  o.warm_start = from_solved_gait;
  if (!from_solved_gait) o.max_iter = std::min(o.max_iter, o.cold_max_iter);
  o.feasibility_tol = options.feasibility_tol;
  o.stop = options.stop;
  SolveRecord record;
  record.solver = "ipopt";
  record.intervals = problem.intervals;
  IpoptRecord ipopt;
  try {
    ipopt = SolveWithIpopt(problem, start, o);
  } catch (const std::exception& e) {
    record.status = SolveStatus::kFailed;
    record.solver_result = std::string("exception: ") + e.what();
    record.z = start.z;
    record.step_length = AtStart(problem, start).step_length;
    return record;
  }
  record.solver_result = ipopt.ipopt_status;
  if (ipopt.continuation_iterations > 0) {
    record.solver_result += " (after " + std::to_string(ipopt.continuation_iterations) +
                            " iterations at the smoothing width c h)";
  }
  if (ipopt.restarts > 0)
    record.solver_result += " (restarted " + std::to_string(ipopt.restarts) + "x from its stalled point)";
  if (ipopt.converged_within_noise) {
    char within[192];
    if (ipopt.kkt.stationarity <= settings.stall_stationarity_tol) {
      std::snprintf(within, sizeof within, ", converged: KKT residuals within the noise (stationarity %.1e)",
                    ipopt.kkt.stationarity);
    } else {
      std::snprintf(within, sizeof within,
                    ", converged: KKT residuals within the noise (stationarity %.1e, a Newton step would "
                    "lower C by %.1e of it)",
                    ipopt.kkt.stationarity, ipopt.kkt.newton_decrease / std::abs(ipopt.kkt.cost));
    }
    record.solver_result += within;
  }
  record.evaluations = ipopt.iterations;
  record.smoothed_cost = ipopt.smoothed_cost;
  record.cost = ipopt.cost;
  record.step_length = ipopt.step_length;
  record.objective = ipopt.objective;
  record.max_violation = ipopt.max_violation;
  record.seconds = ipopt.seconds;
  record.z = ipopt.z;
  record.status = ipopt.status;
  if (!SolvedByIpopt(ipopt) || ipopt.status != SolveStatus::kInfeasible) return record;

  // IPOPT solved the multiple-shooting form, but the single shot of z alone amplifies the
  // integration error past the tolerance (long slow stances, docs/transcription.md): the gait is
  // z restarted from its knot states, judged on their continuity.
  GaitProblem at = problem;
  at.step_length = ipopt.step_length;
  const Eigen::VectorXd w = ToMultipleShooting(at, ipopt.z, ipopt.knot_states);
  const double violation = ShootingViolation(at, w);
  if (violation > options.feasibility_tol) return record;
  char miss[96];
  std::snprintf(miss, sizeof miss, ", judged on its continuity (the single shot of z alone misses by %.1e)",
                ipopt.max_violation);
  record.solver_result += miss;
  record.segments = problem.intervals;
  record.segment_starts.assign(ipopt.knot_states.begin() + 1, ipopt.knot_states.end() - 1);
  record.max_violation = violation;
  const GaitProblem found = AtStepLength(problem, record.step_length);
  const GaitTrajectory gait = EvaluateGait(found, record.z, record.segment_starts);
  record.cost = gait.cost;
  record.objective = gait.cost_weighted + found.swing_cost_per_distance();
  record.status = JudgeSolve(true, record.cost, record.max_violation, options.feasibility_tol);
  return record;
}

}  // namespace

std::shared_ptr<const ExternalSolver> IpoptSolver(const IpoptOptions& options) {
  auto solver = std::make_shared<ExternalSolver>();
  solver->name = "ipopt";
  solver->settings = {{"obj_scaling_factor", options.obj_scaling_factor},
                      {"mu_init", options.mu_init},
                      {"tol", options.tol},
                      {"constr_viol_tol", options.constr_viol_tol},
                      {"max_iter", options.max_iter},
                      {"cold_max_iter", options.cold_max_iter},
                      {"smoothing_continuation_ratio", options.smoothing_continuation_ratio},
                      {"stall_stationarity_tol", options.stall_stationarity_tol},
                      {"stall_complementarity_tol", options.stall_complementarity_tol},
                      {"stall_decrease_tol", options.stall_decrease_tol},
                      {"mumps_mem_percent", options.mumps_mem_percent},
                      {"warm_mu_init", options.warm_mu_init},
                      {"warm_bound_push", options.warm_bound_push},
                      {"warm_force_scaling_below", options.warm_force_scaling_below}};
  solver->user_options = options.extra;
  solver->solve = [options](const GaitProblem& problem, const StartPoint& start, bool from_solved_gait,
                            const SolveOptions& solve_options) {
    return SolveByIpopt(problem, start, from_solved_gait, solve_options, options);
  };
  return solver;
}

}  // namespace gaitopt
