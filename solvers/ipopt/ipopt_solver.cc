// The TNLP adapter: a SparseNlp (no physics) handed to IPOPT's C++ interface (no IPOPT in the
// transcription).
#include "solvers/ipopt/ipopt_solver.h"

#include <IpoptConfig.h>

#include <IpIpoptApplication.hpp>
#include <IpSolveStatistics.hpp>
#include <IpTNLP.hpp>
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <utility>
#include <vector>

#include "model/trajectory.h"
#include "solvers/ipopt/force_scaling.h"
#include "solvers/ipopt/ipopt_options.h"
#include "solvers/ipopt/newton_decrease.h"
#include "transcription/multiple_shooting.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// MUMPS, IPOPT's linear solver in Debian's 3.11.9, is not thread-safe (coin-or/Ipopt#733: 3.14
// added a lock of its own). Every IPOPT call runs under this lock; our callbacks release it while
// they integrate, which is where the time of a solve goes.
std::mutex& IpoptMutex() {
  static std::mutex mutex;
  return mutex;
}

// Inside a callback, on the thread that holds IpoptMutex() through OptimizeTNLP.
class UnlockedWhileEvaluating {
 public:
  UnlockedWhileEvaluating() { IpoptMutex().unlock(); }
  ~UnlockedWhileEvaluating() { IpoptMutex().lock(); }
  UnlockedWhileEvaluating(const UnlockedWhileEvaluating&) = delete;
  UnlockedWhileEvaluating& operator=(const UnlockedWhileEvaluating&) = delete;
};

class SparseNlpAdapter : public Ipopt::TNLP {
 public:
  SparseNlpAdapter(SparseNlp& nlp, const Eigen::VectorXd& start, const std::atomic<bool>* stop)
      : nlp_(nlp), start_(start), solution_(start), stop_(stop) {}

  // Called by IPOPT once per iteration: false ends the solve (User_Requested_Stop).
  bool intermediate_callback(Ipopt::AlgorithmMode, Index, Number, Number, Number, Number, Number, Number,
                             Number, Number, Index, const Ipopt::IpoptData*,
                             Ipopt::IpoptCalculatedQuantities*) override {
    return !StopRequested(stop_);
  }

  // The variables' scaling for IPOPT's user-scaling (nlp_scaling_method user-scaling; see
  // ForceScaling): x scaled by `variable_scaling`, and the objective and the constraints by
  // IPOPT's own gradient-based rule, applied to the gradients in the scaled variables at the start.
  void set_variable_scaling(std::vector<double> variable_scaling) {
    variable_scaling_ = std::move(variable_scaling);
  }

  bool get_scaling_parameters(Number& obj_scaling, bool& use_x_scaling, Index n, Number* x_scaling,
                              bool& use_g_scaling, Index m, Number* g_scaling) override {
    if (static_cast<Index>(variable_scaling_.size()) != n) return false;
    {
      const UnlockedWhileEvaluating unlocked;
      GradientBasedScaling(nlp_, start_, variable_scaling_, obj_scaling, m, g_scaling);
    }
    for (Index i = 0; i < n; ++i) x_scaling[i] = variable_scaling_[i];
    use_x_scaling = true;
    use_g_scaling = true;
    return true;
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    n = nlp_.num_variables();
    m = nlp_.num_constraints();
    nnz_jac_g = static_cast<Index>(nlp_.jacobian_rows().size());
    nnz_h_lag = static_cast<Index>(nlp_.hessian_rows().size());
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index n, Number* x_l, Number* x_u, Index m, Number* g_l, Number* g_u) override {
    Eigen::VectorXd zl, zu, gl, gu;
    nlp_.Bounds(zl, zu, gl, gu);
    // IPOPT reads +-1e19 and beyond as no bound.
    for (Index i = 0; i < n; ++i) {
      x_l[i] = zl[i];
      x_u[i] = zu[i];
    }
    for (Index i = 0; i < m; ++i) {
      g_l[i] = std::isinf(gl[i]) ? -2e19 : gl[i];
      g_u[i] = std::isinf(gu[i]) ? 2e19 : gu[i];
    }
    return true;
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number*, Number*, Index,
                          bool init_lambda, Number*) override {
    if (init_z || init_lambda || !init_x) return false;
    for (Index i = 0; i < n; ++i) x[i] = start_[i];
    return true;
  }

  bool eval_f(Index n, const Number* x, bool, Number& obj_value) override {
    const UnlockedWhileEvaluating unlocked;
    obj_value = nlp_.Cost(Eigen::Map<const Eigen::VectorXd>(x, n));
    return std::isfinite(obj_value);
  }

  bool eval_grad_f(Index n, const Number* x, bool, Number* grad_f) override {
    const UnlockedWhileEvaluating unlocked;
    Eigen::Map<Eigen::VectorXd> g(grad_f, n);
    nlp_.CostGradient(Eigen::Map<const Eigen::VectorXd>(x, n), g);
    return g.allFinite();
  }

  bool eval_g(Index n, const Number* x, bool, Index m, Number* g) override {
    const UnlockedWhileEvaluating unlocked;
    Eigen::Map<Eigen::VectorXd> values(g, m);
    nlp_.Constraints(Eigen::Map<const Eigen::VectorXd>(x, n), values);
    return values.allFinite();
  }

  bool eval_jac_g(Index n, const Number* x, bool, Index, Index nele_jac, Index* i_row, Index* j_col,
                  Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele_jac; ++e) {
        i_row[e] = nlp_.jacobian_rows()[e];
        j_col[e] = nlp_.jacobian_cols()[e];
      }
      return true;
    }
    const UnlockedWhileEvaluating unlocked;
    nlp_.JacobianValues(Eigen::Map<const Eigen::VectorXd>(x, n), values);
    return Eigen::Map<const Eigen::VectorXd>(values, nele_jac).allFinite();
  }

  bool eval_h(Index n, const Number* x, bool, Number obj_factor, Index m, const Number* lambda, bool,
              Index nele_hess, Index* i_row, Index* j_col, Number* values) override {
    if (values == nullptr) {
      for (Index e = 0; e < nele_hess; ++e) {
        i_row[e] = nlp_.hessian_rows()[e];
        j_col[e] = nlp_.hessian_cols()[e];
      }
      return true;
    }
    const UnlockedWhileEvaluating unlocked;
    nlp_.HessianValues(Eigen::Map<const Eigen::VectorXd>(x, n), obj_factor,
                       Eigen::Map<const Eigen::VectorXd>(lambda, m), values);
    return Eigen::Map<const Eigen::VectorXd>(values, nele_hess).allFinite();
  }

  // IPOPT's status and objective are not kept: the caller judges the point by its own recheck.
  // The multipliers are kept for the caller's own KKT check (KktResiduals).
  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_l, const Number* z_u,
                         Index m, const Number*, const Number* lambda, Number, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    solution_ = Eigen::Map<const Eigen::VectorXd>(x, n);
    bound_multipliers_lower_ = Eigen::Map<const Eigen::VectorXd>(z_l, n);
    bound_multipliers_upper_ = Eigen::Map<const Eigen::VectorXd>(z_u, n);
    constraint_multipliers_ = Eigen::Map<const Eigen::VectorXd>(lambda, m);
  }

  const Eigen::VectorXd& solution() const { return solution_; }
  const Eigen::VectorXd& bound_multipliers_lower() const { return bound_multipliers_lower_; }
  const Eigen::VectorXd& bound_multipliers_upper() const { return bound_multipliers_upper_; }
  const Eigen::VectorXd& constraint_multipliers() const { return constraint_multipliers_; }

 private:
  SparseNlp& nlp_;
  Eigen::VectorXd start_, solution_;
  const std::atomic<bool>* stop_;
  Eigen::VectorXd bound_multipliers_lower_, bound_multipliers_upper_, constraint_multipliers_;
  std::vector<double> variable_scaling_;  // empty: IPOPT's own scaling
};

// The first-order optimality residuals of x with IPOPT's multipliers, in the unscaled problem:
// stationarity max |grad f + J^T lambda - z_l + z_u| (IPOPT's Lagrangian f + lambda^T g, bound
// multipliers z >= 0), complementarity the largest product of a multiplier and its bound's or
// inequality's slack. Called under IpoptMutex(), which it releases while it integrates, as the
// callbacks do.
KktResiduals Kkt(SparseNlp& nlp, const SparseNlpAdapter& solved, bool with_newton_decrease) {
  const UnlockedWhileEvaluating unlocked;
  const Eigen::VectorXd& x = solved.solution();
  const Eigen::VectorXd& lambda = solved.constraint_multipliers();
  const Eigen::VectorXd& z_l = solved.bound_multipliers_lower();
  const Eigen::VectorXd& z_u = solved.bound_multipliers_upper();
  KktResiduals kkt;
  if (lambda.size() != nlp.num_constraints() || z_l.size() != x.size() || !x.allFinite()) return kkt;
  Eigen::VectorXd residual(x.size());
  nlp.CostGradient(x, residual);
  std::vector<double> jacobian(nlp.jacobian_rows().size());
  nlp.JacobianValues(x, jacobian.data());
  for (size_t e = 0; e < jacobian.size(); ++e) {
    residual[nlp.jacobian_cols()[e]] += jacobian[e] * lambda[nlp.jacobian_rows()[e]];
  }
  residual += z_u - z_l;
  Eigen::VectorXd x_lower, x_upper, g_lower, g_upper, g(nlp.num_constraints());
  nlp.Bounds(x_lower, x_upper, g_lower, g_upper);
  nlp.Constraints(x, g);
  double complementarity = 0, violation = 0;
  for (int j = 0; j < g.size(); ++j) violation = std::max({violation, g_lower[j] - g[j], g[j] - g_upper[j]});
  for (int i = 0; i < x.size(); ++i) violation = std::max({violation, x_lower[i] - x[i], x[i] - x_upper[i]});
  for (int i = 0; i < x.size(); ++i) {
    if (std::isfinite(x_lower[i])) complementarity = std::max(complementarity, z_l[i] * (x[i] - x_lower[i]));
    if (std::isfinite(x_upper[i])) complementarity = std::max(complementarity, z_u[i] * (x_upper[i] - x[i]));
  }
  for (int j = 0; j < g.size(); ++j) {
    if (g_lower[j] == g_upper[j]) continue;  // equality
    if (std::isfinite(g_upper[j]))
      complementarity = std::max(complementarity, std::max(lambda[j], 0.0) * (g_upper[j] - g[j]));
    if (std::isfinite(g_lower[j]))
      complementarity = std::max(complementarity, std::max(-lambda[j], 0.0) * (g[j] - g_lower[j]));
  }
  kkt.cost = nlp.Cost(x);
  kkt.stationarity = residual.lpNorm<Eigen::Infinity>();
  kkt.complementarity = complementarity;
  kkt.constraint_violation = violation;
  if (with_newton_decrease) kkt.newton_decrease = NewtonDecrease(nlp, x, lambda, z_l, z_u, residual);
  return kkt;
}

// One IPOPT solve of `problem` as it is (no continuation in the smoothing).
IpoptRecord SolveOnce(const GaitProblem& problem, const StartPoint& start, const IpoptOptions& options) {
  const auto begin = std::chrono::steady_clock::now();
  IpoptRecord record;
  MultipleShooting nlp(problem);
  const Eigen::VectorXd w0 = ToMultipleShooting(AtStart(problem, start), start.z, start.knot_states);
  Ipopt::ApplicationReturnStatus status = Ipopt::Internal_Error;
  Eigen::VectorXd w;
  {
    // IPOPT's objects are made, used and released under the lock.
    const std::lock_guard<std::mutex> lock(IpoptMutex());
    Ipopt::SmartPtr<SparseNlpAdapter> adapter = new SparseNlpAdapter(nlp, w0, options.stop);
    Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
    SetOptions(*app, options);
    const std::vector<double> scaling = options.warm_start
                                            ? ForceScaling(problem, w0, options.warm_force_scaling_below)
                                            : std::vector<double>{};
    if (!scaling.empty()) {
      adapter->set_variable_scaling(scaling);
      UseForceScaling(*app, scaling, options);
    }
    status = app->Initialize();
    if (status == Ipopt::Solve_Succeeded) status = app->OptimizeTNLP(adapter);
    if (Ipopt::IsValid(app->Statistics())) record.iterations = app->Statistics()->IterationCount();
    w = adapter->solution();
    // A line search that stalls, or a stop at IPOPT's acceptable level, is judged by our own KKT
    // check: at the fine end-refined grids IPOPT's tolerance lies below the noise of the
    // integration (docs/transcription.md, "IPOPT's stalls at the noise floor"), and a point whose
    // residuals are within it is converged. Otherwise the solve is restarted from its last point
    // with the warm settings: a fresh filter and barrier, from a point near the optimum.
    // With the forces scaled, IPOPT's success is at a tolerance 1/d looser in the other variables
    // (UseForceScaling), so it is judged by our own residuals as a stall is.
    bool scaled_run = !scaling.empty();
    const auto stalled = [&scaled_run](Ipopt::ApplicationReturnStatus s) {
      return s == Ipopt::Restoration_Failed || s == Ipopt::Search_Direction_Becomes_Too_Small ||
             s == Ipopt::Error_In_Step_Computation || s == Ipopt::Solved_To_Acceptable_Level ||
             (scaled_run && s == Ipopt::Solve_Succeeded);
    };
    // Within the noise: stationary to stall_stationarity_tol, or, where the curvature of the spike
    // intervals makes the gradient's rounding floor higher (at V = 0.1, 7e-8 at a point no step
    // could lower by 6e-14 of C), no Newton step on the active set can lower C by more than
    // stall_decrease_tol of it, below what the integration resolves.
    const auto within_noise = [&options](const KktResiduals& kkt) {
      const bool stationary = kkt.stationarity <= options.stall_stationarity_tol ||
                              kkt.newton_decrease <= options.stall_decrease_tol * std::abs(kkt.cost);
      return stationary && kkt.complementarity <= options.stall_complementarity_tol &&
             kkt.constraint_violation <= options.constr_viol_tol;
    };
    const auto judge = [&](const SparseNlpAdapter& solved) {
      KktResiduals kkt = Kkt(nlp, solved, false);
      if (stalled(status) && !within_noise(kkt)) kkt = Kkt(nlp, solved, true);
      return kkt;
    };
    record.kkt = judge(*adapter);
    // The restarts share the first run's iteration budget (max_iter, ours or the user's).
    Index max_iter = options.max_iter;
    app->Options()->GetIntegerValue("max_iter", max_iter, "");
    for (int restart = 0; restart < options.restarts_when_stalled && stalled(status) &&
                          !within_noise(record.kkt) && w.allFinite() && record.iterations < max_iter;
         ++restart) {
      Ipopt::SmartPtr<SparseNlpAdapter> again = new SparseNlpAdapter(nlp, w, options.stop);
      // The restarts of a scaled solve are scaled (unscaled, a restart wanders as the first run
      // would have), but for the last one after a scaled success that our residuals did not
      // confirm: that point is at the optimum to within tol/d, and IPOPT's own unscaled solve
      // finishes it (the even grid at (1.5, 0.5), F_max = 1000, N = 128: stationarity 3.6e-9,
      // 2.2e-9, 1.5e-9, 1.0e-9 after three scaled runs, with no Newton decrease to judge by).
      if (scaled_run && status == Ipopt::Solve_Succeeded && restart == options.restarts_when_stalled - 1) {
        DropForceScaling(*app, options);
        scaled_run = false;
      }
      if (scaled_run) again->set_variable_scaling(scaling);
      app->Options()->SetIntegerValue("max_iter", max_iter - record.iterations);
      app->Options()->SetNumericValue("mu_init", options.warm_mu_init);
      for (const char* push : {"bound_push", "bound_frac", "slack_bound_push", "slack_bound_frac"}) {
        app->Options()->SetNumericValue(push, options.warm_bound_push);
      }
      status = app->OptimizeTNLP(again);
      if (Ipopt::IsValid(app->Statistics())) record.iterations += app->Statistics()->IterationCount();
      w = again->solution();
      record.kkt = judge(*again);
      ++record.restarts;
    }
    record.ipopt_status = ReturnStatusName(status);
    record.converged_within_noise = stalled(status) && within_noise(record.kkt);
    record.force_scaled = !scaling.empty();
    // A force-scaled success whose residuals are not within the noise, and that was not restarted
    // (no iterations left), is not IPOPT's success.
    record.success_not_trusted =
        scaled_run && status == Ipopt::Solve_Succeeded && !record.converged_within_noise;
    if (record.success_not_trusted)
      record.ipopt_status += " at the force-scaled tolerance, KKT residuals above the noise";
  }

  record.smoothed_cost = nlp.Cost(w);
  record.z = ToPaperDecision(problem, w);
  record.knot_states = KnotStates(problem, w);
  record.step_length = StepLengthOf(problem, w);
  // Our own recheck: the paper's transcription and exact integration of z alone, at the D found.
  const GaitProblem found = AtStepLength(problem, record.step_length);
  Transcription paper(found);
  record.max_violation = paper.MaxViolation(record.z);
  const GaitTrajectory gait = EvaluateGait(found, record.z);
  record.cost = gait.cost;
  record.objective = gait.cost_weighted + found.swing_cost_per_distance();
  const bool solved =
      (status == Ipopt::Solve_Succeeded && !record.success_not_trusted) || record.converged_within_noise;
  // IPOPT's verdict that the problem is infeasible ends the solve as SLSQP's converged endings do:
  // terminated, at the point it holds, which our recheck then finds infeasible.
  const bool terminated = solved || status == Ipopt::Infeasible_Problem_Detected;
  record.status = JudgeSolve(terminated, record.cost, record.max_violation, options.feasibility_tol);
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - begin).count();
  return record;
}

}  // namespace

bool SolvedByIpopt(const IpoptRecord& record) {
  return record.ipopt_status == "Solve_Succeeded" || record.converged_within_noise;
}

IpoptRecord SolveWithIpopt(const GaitProblem& problem, const StartPoint& start, const IpoptOptions& options) {
  // Below V_s the smoothing width is c (V/V_s)^4 h (T4): at V = 0.1, 4e-4 of c h. The slow optimum
  // keeps the leg power within that width of zero over most of the stance (the leg hardly changes
  // length on the arc), where s(p) bends with curvature ~1/delta, and IPOPT's Newton steps on it
  // took hundreds of iterations. So the problem is solved first with delta = c h, whose optimum
  // has the same gait and active bounds, and from there, warm, with its own delta
  // (docs/transcription.md, "Continuation in the smoothing width").
  // Iterations and seconds of a continuation that did not converge still count in the record of
  // the direct solve that follows it.
  int spent_iterations = 0;
  double spent_seconds = 0;
  if (problem.smoothing > 0 &&
      problem.smoothing_per_h() < options.smoothing_continuation_ratio * problem.smoothing) {
    GaitProblem wide = problem;
    wide.smoothing_speed = 0;  // delta = c h
    const IpoptRecord first = SolveOnce(wide, start, options);
    spent_iterations = first.iterations;
    spent_seconds = first.seconds;
    // Each stage is judged by IPOPT's own end (or our stall judge), not by the single shot of z:
    // on the longest slow stances (V = 0.1, D = 1.9: a stance of 19 pendulum times) that misses
    // the tolerance at every optimum, and the caller judges the gait on its knot states instead.
    if (SolvedByIpopt(first)) {
      IpoptOptions warm = options;
      warm.warm_start = true;
      IpoptRecord record =
          SolveOnce(problem, StartPoint{first.z, first.knot_states, false, first.step_length}, warm);
      record.continuation_iterations = first.iterations;
      record.iterations += first.iterations;
      record.seconds += first.seconds;
      if (SolvedByIpopt(record)) return record;
      spent_iterations = record.iterations;
      spent_seconds = record.seconds;
    }
  }
  IpoptRecord record = SolveOnce(problem, start, options);
  record.iterations += spent_iterations;
  record.seconds += spent_seconds;
  return record;
}

std::string CheckIpoptOption(const std::string& name, const std::string& value) {
  const std::lock_guard<std::mutex> lock(IpoptMutex());
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app = IpoptApplicationFactory();
  return SetOption(*app, name, value, false);
}

const char* IpoptVersion() {
  return IPOPT_VERSION;
}

}  // namespace gaitopt
