// NLopt SLSQP on the transcription (Methods, "Numerical solution of the optimal control problem"):
// one solve from one start, by single shooting or through multiple shooting, judged by our own
// integration.
#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <atomic>
#include <boost/numeric/odeint.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <mutex>
#include <nlopt.hpp>
#include <random>
#include <stdexcept>
#include <thread>

#include "model/trajectory.h"
#include "solvers/solve.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

using L = DecisionLayout;

// NLopt's variables are x with z = scale * x (elementwise): the transcription sees z, NLopt the
// chain-ruled gradients.
struct Callbacks {
  Transcription* transcription;
  Eigen::VectorXd scale;
  Eigen::VectorXd z;  // z of the last evaluation, kept to avoid an allocation per call
  const std::atomic<bool>* stop = nullptr;
  int evaluations = 0;

  const TranscriptionValues& Eval(unsigned n, const double* x) {
    z = scale.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x, n));
    return transcription->Evaluate(z);
  }
  static double Objective(unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<Callbacks*>(data);
    if (StopRequested(self->stop)) throw nlopt::forced_stop();  // NLopt ends the run and rethrows
    const TranscriptionValues& v = self->Eval(n, x);
    ++self->evaluations;
    if (grad) Eigen::Map<Eigen::RowVectorXd>(grad, n) = v.cost_gradient.cwiseProduct(self->scale.transpose());
    return v.cost;
  }

  // NLopt wants vector-constraint Jacobians row major: grad[i n + j] = dc_i/dz_j.
  using RowMajor = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

  static void Equality(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<Callbacks*>(data);
    const TranscriptionValues& v = self->Eval(n, x);
    Eigen::Map<Eigen::VectorXd>(result, m) = v.equality;
    if (grad) Eigen::Map<RowMajor>(grad, m, n) = v.equality_jacobian * self->scale.asDiagonal();
  }

  static void Inequality(unsigned m, double* result, unsigned n, const double* x, double* grad, void* data) {
    auto* self = static_cast<Callbacks*>(data);
    const TranscriptionValues& v = self->Eval(n, x);
    Eigen::Map<Eigen::VectorXd>(result, m) = v.inequality;
    if (grad) Eigen::Map<RowMajor>(grad, m, n) = v.inequality_jacobian * self->scale.asDiagonal();
  }
};

const char* NloptResultName(nlopt::result r) {
  switch (r) {
    case nlopt::FAILURE: return "failure";
    case nlopt::INVALID_ARGS: return "invalid_args";
    case nlopt::OUT_OF_MEMORY: return "out_of_memory";
    case nlopt::ROUNDOFF_LIMITED: return "roundoff_limited";
    case nlopt::FORCED_STOP: return "forced_stop";
    case nlopt::SUCCESS: return "success";
    case nlopt::STOPVAL_REACHED: return "stopval_reached";
    case nlopt::FTOL_REACHED: return "ftol_reached";
    case nlopt::XTOL_REACHED: return "xtol_reached";
    case nlopt::MAXEVAL_REACHED: return "maxeval_reached";
    case nlopt::MAXTIME_REACHED: return "maxtime_reached";
    default: return "unknown";
  }
}

// A result NLopt calls converged. ROUNDOFF_LIMITED is SLSQP's usual ending near a collisional
// optimum, where the smoothed cost is flat to rounding; the point is kept and judged by its violation.
bool Terminated(nlopt::result r) {
  return r == nlopt::SUCCESS || r == nlopt::FTOL_REACHED || r == nlopt::XTOL_REACHED ||
         r == nlopt::STOPVAL_REACHED || r == nlopt::ROUNDOFF_LIMITED;
}

}  // namespace

const char* SolveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::kConverged: return "converged";
    case SolveStatus::kInfeasible: return "infeasible";
    case SolveStatus::kFailed: return "failed";
  }
  return "failed";
}

std::optional<SolveStatus> ParseSolveStatus(const std::string& name) {
  for (SolveStatus s : {SolveStatus::kConverged, SolveStatus::kInfeasible, SolveStatus::kFailed}) {
    if (name == SolveStatusName(s)) return s;
  }
  return std::nullopt;
}

SolveStatus JudgeSolve(bool terminated, double cost, double max_violation, double feasibility_tol) {
  if (!terminated || !std::isfinite(cost) || !std::isfinite(max_violation)) return SolveStatus::kFailed;
  return max_violation > feasibility_tol ? SolveStatus::kInfeasible : SolveStatus::kConverged;
}

const char* StartKindName(StartKind kind) {
  switch (kind) {
    case StartKind::kWalking: return "walking";
    case StartKind::kRunning: return "running";
    case StartKind::kRandom: return "random";
    case StartKind::kPendular: return "pendular";
    case StartKind::kWarm: return "warm";
    case StartKind::kNeighbour: return "neighbour";
    case StartKind::kFinest: return "finest";
    case StartKind::kRelaxedBound: return "relaxed_bound";
    case StartKind::kFixedStep: return "fixed_step";
    case StartKind::kSpringMass: return "spring_mass";
  }
  return "random";
}

namespace {

// One SLSQP run on `transcription` from x0 (clamped into the bounds).
struct NlpOutcome {
  Eigen::VectorXd x;
  nlopt::result result = nlopt::FAILURE;
  std::string result_name;
  int evaluations = 0;
};

NlpOutcome RunSlsqp(Transcription& transcription, const Eigen::Ref<const Eigen::VectorXd>& x0,
                    const SolveOptions& options) {
  const int n = transcription.num_variables();
  const GaitProblem& problem = transcription.problem();
  const Eigen::VectorXd lb = transcription.lower_bounds(), ub = transcription.upper_bounds();
  const int equalities = 4 * transcription.segments();
  Callbacks callbacks{&transcription, Eigen::VectorXd::Ones(n), Eigen::VectorXd(n), options.stop};
  if (options.equilibrate_forces) {
    // F_k = s u_k with s = 1 / median_k |de/dF_k| at the start, e the continuity residual (T10).
    Eigen::VectorXd start(n);
    for (int i = 0; i < n; ++i) start[i] = std::clamp(x0[i], lb[i], ub[i]);
    const Eigen::RowVectorXd norms = transcription.Evaluate(start).equality_jacobian.colwise().norm();
    std::vector<double> force(norms.data() + L::kForce0, norms.data() + L::kForce0 + problem.intervals + 1);
    std::nth_element(force.begin(), force.begin() + force.size() / 2, force.end());
    const double median = force[force.size() / 2];
    if (std::isfinite(median) && median > 0) {
      callbacks.scale.segment(L::kForce0, problem.intervals + 1)
          .setConstant(std::clamp(1.0 / median, 1e-3, 1e3));
    }
  }
  const Eigen::VectorXd lbs = lb.cwiseQuotient(callbacks.scale), ubs = ub.cwiseQuotient(callbacks.scale);
  nlopt::opt opt(nlopt::LD_SLSQP, n);
  opt.set_lower_bounds(std::vector<double>(lbs.data(), lbs.data() + n));
  opt.set_upper_bounds(std::vector<double>(ubs.data(), ubs.data() + n));
  opt.set_min_objective(&Callbacks::Objective, &callbacks);
  opt.add_equality_mconstraint(&Callbacks::Equality, &callbacks, std::vector<double>(equalities, 1e-10));
  opt.add_inequality_mconstraint(&Callbacks::Inequality, &callbacks,
                                 std::vector<double>(transcription.num_inequalities(), 1e-10));
  opt.set_ftol_rel(options.ftol_rel);
  opt.set_xtol_rel(options.xtol_rel);
  // On a slope four times the level budget: a downhill bounce's positive work is a few per cent of
  // its negative work, and SLSQP needs several thousand evaluations to resolve it (at
  // (1.09, 0.57, -0.1), N = 8: 620 stop short of ftol, 2000 reach it).
  const int budget = (problem.slope == 0 ? 1 : 4) * (300 + 40 * problem.intervals);
  opt.set_maxeval(options.max_evaluations > 0 ? options.max_evaluations : budget);

  std::vector<double> x(n);
  for (int i = 0; i < n; ++i) x[i] = std::clamp(x0[i] / callbacks.scale[i], lbs[i], ubs[i]);
  NlpOutcome out;
  double value = 0;
  try {
    out.result = opt.optimize(x, value);
    out.result_name = NloptResultName(out.result);
  } catch (const nlopt::roundoff_limited&) {
    // NLopt 2.7.1 throws this after x has been updated: the point is still the solver's best.
    out.result = nlopt::ROUNDOFF_LIMITED;
    out.result_name = NloptResultName(out.result);
  } catch (const std::exception& e) {
    out.result = nlopt::FAILURE;
    out.result_name = std::string("exception: ") + e.what();
  }
  if (StopRequested(options.stop)) throw Interrupted();
  out.x = callbacks.scale.cwiseProduct(Eigen::Map<const Eigen::VectorXd>(x.data(), n));
  out.evaluations = callbacks.evaluations;
  return out;
}

// The paper's decision vector of a transcription's x (any segments dropped), with D appended where
// the step is free: the single-shooting vector of the same gait.
Eigen::VectorXd SingleShot(const GaitProblem& problem, const Eigen::VectorXd& x) {
  const int n0 = L::size(problem.intervals);
  if (!problem.free_step) return x.head(n0);
  Eigen::VectorXd single(n0 + 1);
  single << x.head(n0), x[x.size() - 1];
  return single;
}

// Judges a point of the paper's (single-shooting) transcription, whatever produced it.
void Judge(const GaitProblem& problem, const NlpOutcome& nlp, const SolveOptions& options,
           SolveRecord& record) {
  Transcription transcription(problem);
  const Eigen::VectorXd single = SingleShot(problem, nlp.x);
  record.intervals = problem.intervals;
  record.z = single.head(L::size(problem.intervals));
  record.step_length = problem.free_step ? single[single.size() - 1] : problem.step_length;
  record.solver_result = nlp.result_name;
  record.evaluations += nlp.evaluations;
  record.smoothed_cost = transcription.Evaluate(single).cost;
  record.max_violation = transcription.MaxViolation(single);
  const GaitProblem found = AtStepLength(problem, record.step_length);
  const GaitTrajectory gait = EvaluateGait(found, record.z);
  record.cost = gait.cost;
  record.objective = gait.cost_weighted + found.swing_cost_per_distance();
  // NLopt 2.7.1 can report success at an infeasible point: judge feasibility ourselves.
  record.status =
      JudgeSolve(Terminated(nlp.result), record.cost, record.max_violation, options.feasibility_tol);
}

// The record, with the wall time since t0.
SolveRecord Finished(SolveRecord record, std::chrono::steady_clock::time_point t0) {
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return record;
}

}  // namespace

GaitProblem AtStart(const GaitProblem& problem, const StartPoint& start) {
  GaitProblem p = problem;
  if (p.free_step && start.step_length > 0)
    p.step_length = std::clamp(start.step_length, p.step_min, p.step_max);
  return p;
}

SolveRecord SolveFrom(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z0,
                      const SolveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Transcription transcription(problem);
  if (z0.size() != L::size(problem.intervals))
    throw std::invalid_argument("start point size does not match N");
  Eigen::VectorXd x0(transcription.num_variables());
  x0.head(z0.size()) = z0;
  if (problem.free_step) x0[transcription.step_index()] = problem.step_length;
  SolveRecord record;
  Judge(problem, RunSlsqp(transcription, x0, options), options, record);
  return Finished(std::move(record), t0);
}

SolveRecord SolveFromMultipleShooting(const GaitProblem& problem, const StartPoint& start, int segments,
                                      const SolveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Transcription shooting(problem, segments);
  const int n0 = DecisionLayout::size(problem.intervals);
  if (start.z.size() != n0) throw std::invalid_argument("start point size does not match N");
  if (!start.knot_states.empty() && static_cast<int>(start.knot_states.size()) != problem.intervals + 1)
    throw std::invalid_argument("start point has a knot state count other than N + 1");
  // Segment starts from the start's own knot states where it has them, else from its single shot,
  // a guess that the continuity equalities correct but that drifts exponentially over a long
  // stance near the top of the pendulum.
  Eigen::VectorXd x0(shooting.num_variables());
  x0.head(n0) = start.z;
  const std::vector<MassState> states =
      start.knot_states.empty() ? EvaluateGait(problem, start.z).knots : start.knot_states;
  const int per_segment = problem.intervals / segments;
  for (int j = 1; j < segments; ++j) {
    const MassState& s = states[j * per_segment];
    x0.segment<4>(n0 + 4 * (j - 1)) << s.x, s.y, s.xdot, s.ydot;
  }
  if (problem.free_step) x0[shooting.step_index()] = problem.step_length;
  for (int i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) x0[i] = 0.0;
  }
  const NlpOutcome coarse = RunSlsqp(shooting, x0, options);
  // Then the paper's transcription from there, so that the result is its optimum.
  Transcription single(problem);
  const NlpOutcome polished = RunSlsqp(single, SingleShot(problem, coarse.x), options);
  SolveRecord record;
  record.segments = segments;
  record.evaluations = coarse.evaluations;
  Judge(problem, polished, options, record);
  record.solver_result = "multiple shooting " + coarse.result_name + ", then " + polished.result_name;

  // The multiple-shooting point itself, judged by the paper's transcription where its single shot
  // reaches the tolerance. Over the longest slow stances (step periods ~8-19 at V = 0.1) it cannot:
  // the single shot amplifies the 1e-12 integration error past the tolerance whatever the forces,
  // and the polish stops near the tolerance or at a dearer point (8e-5 dearer at (0.1, 1.9),
  // N = 32). A point that meets the multiple-shooting constraints is still a periodic gait, held
  // as z with its segment starts, and is reported as such, saying so.
  SolveRecord kept;
  kept.segments = segments;
  Judge(problem, coarse, options, kept);
  kept.evaluations += polished.evaluations;
  const double shooting_violation = shooting.MaxViolation(coarse.x);
  const bool shooting_feasible = Terminated(coarse.result) && shooting_violation <= options.feasibility_tol;
  if (shooting_feasible && kept.status != SolveStatus::kConverged) {
    char miss[64];
    std::snprintf(miss, sizeof miss, "the single shot of z alone misses by %.1e", kept.max_violation);
    for (int j = 1; j < segments; ++j) {
      const auto s = coarse.x.segment<4>(n0 + 4 * (j - 1));
      kept.segment_starts.push_back({s[0], s[1], s[2], s[3]});
    }
    kept.smoothed_cost = shooting.Evaluate(coarse.x).cost;
    kept.max_violation = shooting_violation;
    const GaitProblem found = AtStepLength(problem, kept.step_length);
    const GaitTrajectory gait = EvaluateGait(found, kept.z, kept.segment_starts);
    kept.cost = gait.cost;
    kept.objective = gait.cost_weighted + found.swing_cost_per_distance();
    kept.status = JudgeSolve(true, kept.cost, kept.max_violation, options.feasibility_tol);
    kept.solver_result = "multiple shooting " + coarse.result_name + ", judged on its continuity (" + miss +
                         "; polish " + polished.result_name + ")";
  } else {
    kept.solver_result =
        "multiple shooting " + coarse.result_name + ", kept (polish " + polished.result_name + ")";
  }
  // The polish stands unless it failed where the multiple-shooting point converged, or raised
  // the cost above it.
  const bool kept_converged = kept.status == SolveStatus::kConverged;
  const auto ranked = [&](const SolveRecord& r) { return problem.free_step ? r.objective : r.cost; };
  const bool polish_stands = record.status == SolveStatus::kConverged
                                 ? !kept_converged || ranked(record) <= ranked(kept) * (1 + 1e-8)
                                 : !kept_converged;
  return Finished(std::move(polish_stands ? record : kept), t0);
}

}  // namespace gaitopt
