// NLopt SLSQP on the transcription: start points, one solve, multi-start over a sequence of grids,
// and Richardson extrapolation in 1/N (Methods, "Numerical solution of the optimal control problem").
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

#include "optimizer/optimizer.h"

namespace gaitopt {
namespace {

using L = DecisionLayout;

// Uniform double in [lo, hi) from the top 53 bits, so the starts do not depend on how a standard
// library implements its distributions.
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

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

const char* StartKindName(StartKind kind) {
  switch (kind) {
    case StartKind::kWalking: return "walking";
    case StartKind::kRunning: return "running";
    case StartKind::kRandom: return "random";
    case StartKind::kPendular: return "pendular";
    case StartKind::kWarm: return "warm";
    case StartKind::kNeighbour: return "neighbour";
    case StartKind::kFinest: return "finest";
  }
  return "random";
}

namespace {

// A rigid-leg arc from -phi to +phi entered at speed u and lasting arc_time, with the leg force of
// the radial balance, F = 3 cos(theta) - 2 cos(phi) - u^2, at every knot: the pendulum
// theta'' = sin(theta) integrated from theta = -phi, whose states are kept as the knot states.
// The collisions are left out, so the start is not periodic: the solver has to find push-off and
// heel strike. At slow speeds the arc creeps over the top for most of its time, which a guess
// linear in time misses badly enough for SLSQP to fail.
StartPoint ArcStart(const GaitProblem& p, double phi, double u, double arc_time) {
  const int n = p.intervals;
  StartPoint start;
  start.z.resize(L::size(n));
  Eigen::VectorXd& z = start.z;
  const double stance = std::clamp(arc_time, p.min_stance, p.step_time());
  using Pendulum = std::array<double, 2>;  // theta from the vertical, positive forward; theta'
  Pendulum arc = {-phi, u};
  auto stepper = boost::numeric::odeint::make_controlled(
      1e-10, 1e-10, boost::numeric::odeint::runge_kutta_dopri5<Pendulum>());
  for (int i = 0; i <= n; ++i) {
    if (i > 0) {
      boost::numeric::odeint::integrate_adaptive(
          stepper,
          [](const Pendulum& s, Pendulum& ds, double) {
            ds = {s[1], std::sin(s[0])};
          },
          arc, stance * p.knot_fraction(i - 1), stance * p.knot_fraction(i),
          0.1 * stance * (p.knot_fraction(i) - p.knot_fraction(i - 1)));
    }
    const double force = 3.0 * std::cos(arc[0]) - 2.0 * std::cos(phi) - u * u;
    z[L::kForce0 + i] = std::clamp(force, p.force_min, p.force_max);
    const double c = std::cos(arc[0]), s = std::sin(arc[0]);
    start.knot_states.push_back({s, c, arc[1] * c, -arc[1] * s});
  }
  const MassState& first = start.knot_states.front();
  z[L::kX0] = first.x;
  z[L::kY0] = first.y;
  z[L::kXdot0] = first.xdot;
  z[L::kYdot0] = first.ydot;
  z[L::stance_time(n)] = stance;
  return start;
}

}  // namespace

StartPoint WalkingStart(const GaitProblem& p) {
  // The arc of the collisional walk, filling the period. Below V ~ D/30 its arc time has no
  // closed form here (docs/collisional.md, W3): then an arc entered fast enough to pass the top
  // at about V, v^2 = V^2 + 2 (1 - cos phi).
  const double phi = std::asin(0.5 * p.step_length);
  double speed = std::sqrt(p.speed * p.speed + 2.0 * (1.0 - std::cos(phi)));
  try {
    speed = InvertedPendulumWalk(p.speed, p.step_length).pushoff_speed;
  } catch (const std::invalid_argument&) {
  }
  return ArcStart(p, phi, speed, p.step_time());
}

StartPoint PendularStart(const GaitProblem& p) {
  // The arc of the best collisional pendular run, then its flight; where that optimum is an
  // impulsive run (no arc), a short arc of a tenth of the feasible angles instead. Below the
  // speeds of the closed-form arc time, the running-like start.
  PendularRun best;
  try {
    best = OptimalPendularRun(p.speed, p.step_length);
  } catch (const std::invalid_argument&) {
    return {RunningStart(p), {}};
  }
  const double phi_max = std::asin(0.5 * p.step_length);
  const PendularRun run = best.angle > 0 ? best : PendularRunAt(p.speed, p.step_length, 0.1 * phi_max);
  return ArcStart(p, run.angle, run.arc_speed, run.arc_time);
}

Eigen::VectorXd RunningStart(const GaitProblem& p) {
  // A bounce: stance of 30% of the period centred under the foot, symmetric flight, and a
  // half-sine force whose impulse carries the weight over the whole period.
  const int n = p.intervals;
  const double period = p.step_time();
  const double stance = std::max(0.3 * period, 2.0 * p.min_stance);
  const double flight = period - stance;
  Eigen::VectorXd z(L::size(n));
  z[L::kX0] = -std::min(0.5 * p.speed * stance, 0.9);
  z[L::kY0] = 0.95 * std::sqrt(1.0 - z[L::kX0] * z[L::kX0]);
  z[L::kXdot0] = p.speed;
  z[L::kYdot0] = -0.5 * flight;
  const double amplitude = 0.5 * M_PI * period / stance;
  for (int i = 0; i <= n; ++i) {
    z[L::kForce0 + i] = std::clamp(amplitude * std::sin(M_PI * p.knot_fraction(i)), p.force_min, p.force_max);
  }
  z[L::stance_time(n)] = stance;
  return z;
}

Eigen::VectorXd RandomStart(const GaitProblem& p, std::uint64_t seed, int index) {
  std::seed_seq sequence{static_cast<std::uint32_t>(seed), static_cast<std::uint32_t>(seed >> 32),
                         static_cast<std::uint32_t>(index)};
  std::mt19937_64 rng(sequence);
  const int n = p.intervals;
  const double period = p.step_time();
  Eigen::VectorXd z(L::size(n));
  z[L::kX0] = Uniform(rng, -0.6, 0.0);
  z[L::kY0] = Uniform(rng, 0.7, 1.0) * std::sqrt(1.0 - z[L::kX0] * z[L::kX0]);
  z[L::kXdot0] = Uniform(rng, 0.5, 1.5) * p.speed;
  z[L::kYdot0] = Uniform(rng, -0.5, 0.5);
  const double stance = std::max(Uniform(rng, 0.1, 1.0) * period, p.min_stance);
  const double mean_force = period / stance;
  for (int i = 0; i <= n; ++i) {
    z[L::kForce0 + i] = std::clamp(Uniform(rng, 0.0, 2.0 * mean_force), p.force_min, p.force_max);
  }
  z[L::stance_time(n)] = stance;
  return z;
}

namespace {

// Where knot j of `to` lies on the grid of `from` intervals of the same end refinement: the
// interval k and the fraction of it.
struct GridPosition {
  int k = 0;
  double fraction = 0;
};
GridPosition PositionOnGrid(const GaitProblem& to, int j, int from) {
  GaitProblem source = to;
  source.intervals = from;
  const double t = to.knot_fraction(j);
  int k = 0;
  while (k < from - 1 && source.knot_fraction(k + 1) <= t) ++k;
  const double a = source.knot_fraction(k), b = source.knot_fraction(k + 1);
  return {k, std::clamp((t - a) / (b - a), 0.0, 1.0)};
}

}  // namespace

Eigen::VectorXd ResampleDecision(const Eigen::Ref<const Eigen::VectorXd>& z, const GaitProblem& p) {
  const int from = static_cast<int>(z.size()) - 6;
  if (from < 1) throw std::invalid_argument("decision vector too short to resample");
  if (from < 2 * p.end_refinement) {
    throw std::invalid_argument("a decision vector of " + std::to_string(from) +
                                " intervals is not on a grid of end refinement " +
                                std::to_string(p.end_refinement));
  }
  const int to = p.intervals;
  Eigen::VectorXd out(L::size(to));
  out.head<4>() = z.head<4>();
  for (int j = 0; j <= to; ++j) {
    const GridPosition g = PositionOnGrid(p, j, from);
    out[L::kForce0 + j] = (1.0 - g.fraction) * z[L::kForce0 + g.k] + g.fraction * z[L::kForce0 + g.k + 1];
  }
  out[L::stance_time(to)] = z[L::stance_time(from)];
  return out;
}

StartPoint ResampleStart(const StartPoint& start, const GaitProblem& p) {
  StartPoint out{ResampleDecision(start.z, p), {}, start.single_shot_misses};
  if (start.knot_states.empty()) return out;
  const int from = static_cast<int>(start.z.size()) - 6;
  if (static_cast<int>(start.knot_states.size()) != from + 1)
    throw std::invalid_argument("start has " + std::to_string(start.knot_states.size()) +
                                " knot states for " + std::to_string(from) + " intervals");
  // Cubic Hermite interpolation in time through the old knots, positions with their velocities.
  GaitProblem source = p;
  source.intervals = from;
  const double stance_time = start.z[L::stance_time(from)];
  const int to = p.intervals;
  for (int j = 0; j <= to; ++j) {
    const GridPosition g = PositionOnGrid(p, j, from);
    const double h = stance_time * (source.knot_fraction(g.k + 1) - source.knot_fraction(g.k));
    const double t = g.fraction;
    const MassState& a = start.knot_states[g.k];
    const MassState& b = start.knot_states[g.k + 1];
    const double h00 = (1 + 2 * t) * (1 - t) * (1 - t), h10 = t * (1 - t) * (1 - t);
    const double h01 = t * t * (3 - 2 * t), h11 = t * t * (t - 1);
    const double d00 = 6 * t * (t - 1), d10 = (1 - t) * (1 - 3 * t);
    const double d01 = -d00, d11 = t * (3 * t - 2);
    const auto position = [&](double p0, double v0, double p1, double v1) {
      return h00 * p0 + h10 * h * v0 + h01 * p1 + h11 * h * v1;
    };
    const auto velocity = [&](double p0, double v0, double p1, double v1) {
      return (d00 * p0 + d01 * p1) / h + d10 * v0 + d11 * v1;
    };
    out.knot_states.push_back({position(a.x, a.xdot, b.x, b.xdot), position(a.y, a.ydot, b.y, b.ydot),
                               velocity(a.x, a.xdot, b.x, b.xdot), velocity(a.y, a.ydot, b.y, b.ydot)});
  }
  return out;
}

StartPoint SolvedStart(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                       const std::vector<MassState>& segment_starts) {
  return {z, EvaluateGait(problem, z, segment_starts).knots, !segment_starts.empty()};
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
                                 std::vector<double>(problem.intervals + 1, 1e-10));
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

// Judges a point of the paper's (single-shooting) transcription, whatever produced it.
void Judge(const GaitProblem& problem, const NlpOutcome& nlp, const SolveOptions& options,
           SolveRecord& record) {
  Transcription transcription(problem);
  record.intervals = problem.intervals;
  record.z = nlp.x.head(DecisionLayout::size(problem.intervals));
  record.solver_result = nlp.result_name;
  record.evaluations += nlp.evaluations;
  record.smoothed_cost = transcription.Evaluate(record.z).cost;
  record.max_violation = transcription.MaxViolation(record.z);
  record.cost = EvaluateGait(problem, record.z).cost;
  // NLopt 2.7.1 can report success at an infeasible point: judge feasibility ourselves.
  const bool finite = std::isfinite(record.cost) && std::isfinite(record.max_violation);
  if (!finite || !Terminated(nlp.result)) {
    record.status = SolveStatus::kFailed;
  } else if (record.max_violation > options.feasibility_tol) {
    record.status = SolveStatus::kInfeasible;
  } else {
    record.status = SolveStatus::kConverged;
  }
}

// The record, with the wall time since t0.
SolveRecord Finished(SolveRecord record, std::chrono::steady_clock::time_point t0) {
  record.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return record;
}

}  // namespace

SolveRecord SolveFrom(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z0,
                      const SolveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  Transcription transcription(problem);
  if (z0.size() != transcription.num_variables())
    throw std::invalid_argument("start point size does not match N");
  SolveRecord record;
  Judge(problem, RunSlsqp(transcription, z0, options), options, record);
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
  for (int i = 0; i < x0.size(); ++i) {
    if (!std::isfinite(x0[i])) x0[i] = 0.0;
  }
  const NlpOutcome coarse = RunSlsqp(shooting, x0, options);
  // Then the paper's transcription from there, so that the result is its optimum.
  Transcription single(problem);
  const NlpOutcome polished = RunSlsqp(single, coarse.x.head(n0), options);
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
    kept.cost = EvaluateGait(problem, kept.z, kept.segment_starts).cost;
    kept.status = std::isfinite(kept.cost) ? SolveStatus::kConverged : SolveStatus::kFailed;
    kept.solver_result = "multiple shooting " + coarse.result_name + ", judged on its continuity (" + miss +
                         "; polish " + polished.result_name + ")";
  } else {
    kept.solver_result =
        "multiple shooting " + coarse.result_name + ", kept (polish " + polished.result_name + ")";
  }
  // The polish stands unless it failed where the multiple-shooting point converged, or raised
  // the cost above it.
  const bool kept_converged = kept.status == SolveStatus::kConverged;
  const bool polish_stands = record.status == SolveStatus::kConverged
                                 ? !kept_converged || record.cost <= kept.cost * (1 + 1e-8)
                                 : !kept_converged;
  return Finished(std::move(polish_stands ? record : kept), t0);
}

double ExtrapolateCost(const std::vector<double>& grid_sizes, const std::vector<double>& costs, int order) {
  const int points = order + 1;
  if (order < 1 || grid_sizes.size() != costs.size() || static_cast<int>(costs.size()) < points) {
    throw std::invalid_argument("extrapolation needs order + 1 grid sizes with a cost each");
  }
  // Solve C(n_i) = C_inf + sum_k a_k n_i^-k through the last `points` grids.
  Eigen::MatrixXd a(points, points);
  Eigen::VectorXd b(points);
  const int first = static_cast<int>(costs.size()) - points;
  for (int i = 0; i < points; ++i) {
    const double inv = 1.0 / grid_sizes[first + i];
    for (int k = 0; k < points; ++k) a(i, k) = std::pow(inv, k);
    b[i] = costs[first + i];
  }
  return a.fullPivLu().solve(b)[0];
}

namespace {

// Segments of multiple shooting on p's grid: of at most about two time units sqrt(l_max/g), two
// e-folding times of the pendulum (an error growth of e^2), and at least
// options.shooting_segments; the smallest such divisor of N.
int ShootingSegments(const GaitProblem& p, const SolveOptions& options) {
  constexpr double kSegmentTime = 2.0;
  const int n = p.intervals;
  const int by_time = static_cast<int>(std::ceil(p.step_time() / kSegmentTime));
  int segments = std::min(n, std::max(options.shooting_segments, by_time));
  while (segments < n && n % segments != 0) ++segments;
  return segments;
}

// The last three costs differ by less than 1e-9 (relative): a series that no longer changes
// (impulsive running, exact at any N) has no order to observe.
bool LastThreeAreFlat(const std::vector<double>& costs) {
  const size_t last = costs.size() - 1;
  return std::abs(costs[last - 2] - costs[last]) <= 1e-9 * std::abs(costs[last]);
}

}  // namespace

namespace {

// A solved gait of `problem` as a start. One that came through multiple shooting is solved from by
// multiple shooting straight away: its single shot failed, and on another grid it would again,
// after the whole evaluation budget.
StartPoint FromSolve(const GaitProblem& problem, const SolveRecord& solve) {
  StartPoint start = SolvedStart(problem, solve.z, solve.segment_starts);
  start.single_shot_misses |= solve.segments > 1;
  return start;
}

// Runs task(k) for k = 0..count-1 on up to `jobs` threads (0: all cores), the calling thread
// among them. Each task writes only its own slot of the caller's storage, so the results do not
// depend on the thread count or on which thread ran which task. The first exception caught is
// rethrown after all threads have stopped.
template <typename Task>
void ParallelFor(int count, int jobs, const Task& task) {
  const int hardware = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int threads = std::min(count, jobs > 0 ? jobs : hardware);
  if (threads <= 1) {
    for (int k = 0; k < count; ++k) task(k);
    return;
  }
  std::atomic<int> next{0};
  std::mutex mutex;
  std::exception_ptr error;
  const auto worker = [&] {
    try {
      for (int k = next++; k < count; k = next++) task(k);
    } catch (...) {
      const std::lock_guard<std::mutex> lock(mutex);
      if (!error) error = std::current_exception();
      next = count;
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < threads; ++j) pool.emplace_back(worker);
  worker();
  for (std::thread& t : pool) t.join();
  if (error) std::rethrow_exception(error);
}

// Solves p from `start` by the paper's single shooting and, where that does not converge, again
// through multiple shooting (a long stance over an inverted pendulum is an ill-conditioned single
// shot); by multiple shooting straight away where the start's single shot is known to miss.
// Appends every solve to `solves`, the single shot as `index`, the multiple shooting as
// `retry_index`. True if the last converged.
bool SolveAndRecord(const GaitProblem& p, const StartPoint& start, StartKind kind, int index, int retry_index,
                    const SolveOptions& options, std::vector<SolveRecord>& solves) {
  const bool shooting = options.shooting_segments > 1;
  if (StopRequested(options.stop)) throw Interrupted();
  const auto record = [&](SolveRecord r, int start_index) {
    // An external solver stopped by options.stop returns a record; it is not a result.
    if (StopRequested(options.stop)) throw Interrupted();
    r.start = kind;
    r.start_index = start_index;
    solves.push_back(std::move(r));
    return solves.back().status == SolveStatus::kConverged;
  };
  if (options.solver) {
    const bool from_solved_gait = kind == StartKind::kWarm || kind == StartKind::kFinest;
    if (record(options.solver->solve(p, start, from_solved_gait, options), index)) return true;
    if (p.intervals > options.slsqp_fallback_max_intervals) return false;
  }
  if (!(start.single_shot_misses && shooting) && record(SolveFrom(p, start.z, options), index)) return true;
  return shooting &&
         record(SolveFromMultipleShooting(p, start, ShootingSegments(p, options), options), retry_index);
}

// The collisional gaits of (V, D), whose least cost bounds every grid's C from below (the limit
// F_max -> infinity of the paper's problem); none where tension is allowed, (V, D) has none, or on
// a slope (the level-ground formulas).
std::optional<CollisionalGaits> LeastWorkLimit(const GaitProblem& p) {
  if (p.force_min < 0 || p.slope != 0) return std::nullopt;
  try {
    return Collisional(p.speed, p.step_length);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

}  // namespace

CostAnswer AnswerCost(double finest_cost, std::optional<double> cost_extrapolated,
                      std::optional<double> cost_extrapolated_quadratic) {
  CostAnswer a;
  if (cost_extrapolated_quadratic) {
    a.value = *cost_extrapolated_quadratic;
    a.source = "C_inf (quadratic)";
    if (cost_extrapolated) a.estimated_error = std::abs(*cost_extrapolated_quadratic - *cost_extrapolated);
  } else if (cost_extrapolated) {
    a.value = *cost_extrapolated;
    a.source = "C_inf (linear)";
  } else {
    a.value = finest_cost;
    a.source = "C (finest grid)";
  }
  return a;
}

CostAnswer AnswerCost(const OptimizeResult& result) {
  return AnswerCost(result.trajectory.cost, result.cost_extrapolated, result.cost_extrapolated_quadratic);
}

std::vector<std::string> OptimizeWarnings(const OptimizeResult& result) {
  std::vector<std::string> warnings;
  const GaitProblem& p = result.problem;
  if (result.status != SolveStatus::kConverged) return warnings;
  const CostAnswer answer = AnswerCost(result);
  const double error = answer.estimated_error.value_or(0.0);
  const std::optional<CollisionalGaits> analytic = LeastWorkLimit(p);
  const double optimum = analytic ? analytic->optimal_cost : 0.0;
  const double below = optimum - answer.value;
  if (analytic && below > error + 1e-9 * optimum) {
    char estimate[64] = "none (fewer than three grids converged)";
    if (answer.estimated_error) std::snprintf(estimate, sizeof estimate, "%.2g (relative)", error / optimum);
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s %.6f lies %.2g (relative) below the optimal collisional gait (%s, %.6f), more than its "
                  "estimated error %s: the grids are not yet asymptotic; refine them (--refine, --max-knots) "
                  "before trusting it",
                  answer.source, answer.value, below / optimum, GaitLabelName(analytic->optimal), optimum,
                  estimate);
    warnings.emplace_back(text);
  }
  // Refinement asked for, but stopped before the two fits agreed.
  const double tol = result.options.refine_tol;
  if (tol > 0 && answer.estimated_error && error > tol * CostErrorScale(answer.value, p.slope)) {
    char text[512];
    std::snprintf(
        text, sizeof text,
        "the estimated error of %s, %.2g (relative), is above the refinement tolerance %.2g: the "
        "refinement stopped at N = %d (the finest allowed is %d; a finer grid may not have converged)",
        answer.source, error / CostErrorScale(answer.value, p.slope), tol, p.intervals,
        result.options.max_intervals);
    warnings.emplace_back(text);
  }
  return warnings;
}

std::optional<double> ObservedOrder(const std::vector<double>& grid_sizes, const std::vector<double>& costs) {
  if (grid_sizes.size() != costs.size() || costs.size() < 3) {
    throw std::invalid_argument("the observed order needs three grid sizes with a cost each");
  }
  const size_t last = costs.size() - 1;
  const double n1 = grid_sizes[last - 2], n2 = grid_sizes[last - 1], n3 = grid_sizes[last];
  if (!(n1 < n2 && n2 < n3)) throw std::invalid_argument("the observed order needs increasing grid sizes");
  if (LastThreeAreFlat(costs)) return std::nullopt;
  const double ratio = (costs[last - 2] - costs[last - 1]) / (costs[last - 1] - costs[last]);
  // g(p) = (N1^-p - N2^-p) / (N2^-p - N3^-p) increases with p; for a doubling g(p) = 2^p.
  const auto g = [&](double p) {
    return (std::pow(n1, -p) - std::pow(n2, -p)) / (std::pow(n2, -p) - std::pow(n3, -p));
  };
  double lo = 1.0 / 16, hi = 16.0;
  if (!std::isfinite(ratio) || ratio < g(lo) || ratio > g(hi)) return std::nullopt;
  for (int i = 0; i < 100 && hi - lo > 1e-12 * hi; ++i) {
    const double mid = std::sqrt(lo * hi);
    (g(mid) < ratio ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

OptimizeResult Optimize(const GaitProblem& base, const SolveOptions& options) {
  const auto t0 = std::chrono::steady_clock::now();
  if (options.intervals.empty()) throw std::invalid_argument("knots: at least one grid size is needed");
  if (options.starts < 1)
    throw std::invalid_argument("starts = " + std::to_string(options.starts) + ": must be >= 1");
  std::vector<int> grids = options.intervals;
  std::sort(grids.begin(), grids.end());
  grids.erase(std::unique(grids.begin(), grids.end()), grids.end());
  for (int n : grids) {
    GaitProblem p = base;
    p.intervals = n;
    ValidateProblem(p);
  }

  // The solves that continue from a solved gait of the same (V, D) on another grid.
  SolveOptions continuation = options;
  continuation.equilibrate_forces = true;
  OptimizeResult out;
  out.options = options;
  out.options.intervals = grids;
  std::vector<int> converged_grids;
  // The extrapolation variable of each converged grid, tau_s / h.
  const auto converged_sizes = [&] {
    std::vector<double> sizes;
    for (const int n : converged_grids) {
      GaitProblem q = base;
      q.intervals = n;
      sizes.push_back(q.grid_size());
    }
    return sizes;
  };
  std::vector<double> converged_costs;
  int previous_best = -1;
  size_t finest_first = 0;  // first solve of the current (in the end, the finest) grid
  for (int n : grids) {
    GaitProblem p = base;
    p.intervals = n;
    std::vector<std::pair<StartKind, StartPoint>> starts;
    const bool seeded = options.starts_on_every_grid || n == grids.front() || previous_best < 0;
    for (int k = 0; seeded && k < options.starts; ++k) {
      if (k == 0)
        starts.emplace_back(StartKind::kWalking, WalkingStart(p));
      else if (k == 1)
        starts.emplace_back(StartKind::kRunning, StartPoint{RunningStart(p), {}});
      else if (k == 2)
        starts.emplace_back(StartKind::kPendular, PendularStart(p));
      else
        starts.emplace_back(StartKind::kRandom, StartPoint{RandomStart(p, options.seed, k), {}});
    }
    if (previous_best >= 0) {
      const SolveRecord& warm = out.solves[previous_best];
      GaitProblem coarser = p;
      coarser.intervals = warm.intervals;
      starts.emplace_back(StartKind::kWarm, ResampleStart(FromSolve(coarser, warm), p));
    }
    for (size_t k = 0; seeded && k < options.extra_starts.size(); ++k) {
      starts.emplace_back(StartKind::kNeighbour, ResampleStart(options.extra_starts[k], p));
    }
    if (starts.empty()) starts.emplace_back(StartKind::kWalking, WalkingStart(p));

    const size_t first = out.solves.size();
    finest_first = first;
    // The starts of one grid are independent: solved in parallel, recorded in start order.
    std::vector<std::vector<SolveRecord>> per_start(starts.size());
    ParallelFor(static_cast<int>(starts.size()), options.jobs, [&](int k) {
      const SolveOptions& o = starts[k].first == StartKind::kWarm ? continuation : options;
      SolveAndRecord(p, starts[k].second, starts[k].first, k, static_cast<int>(starts.size()) + k, o,
                     per_start[k]);
    });
    for (std::vector<SolveRecord>& records : per_start) {
      for (SolveRecord& r : records) out.solves.push_back(std::move(r));
    }
    // Best: the cheapest converged solve, a tie to the earlier record, so that the warm start of
    // the next grid does not depend on the thread count.
    int best = -1;
    for (size_t i = first; i < out.solves.size(); ++i) {
      const SolveRecord& r = out.solves[i];
      if (r.status != SolveStatus::kConverged) continue;
      if (best < 0 || r.cost < out.solves[best].cost) best = static_cast<int>(i);
    }
    out.best_per_grid.push_back(best);
    if (best >= 0) {
      converged_grids.push_back(n);
      converged_costs.push_back(out.solves[best].cost);
      previous_best = best;
    }
  }
  // Refinement (T9): a grid twice the finest, from the finest solution, while the two fits disagree.
  // A refined grid that does not converge is recorded among the solves but not used.
  const std::optional<CollisionalGaits> limit = options.refine_tol > 0 ? LeastWorkLimit(base) : std::nullopt;
  while (options.refine_tol > 0 && converged_grids.size() >= 3 && converged_grids.back() == grids.back() &&
         2 * grids.back() <= options.max_intervals) {
    const double linear = ExtrapolateCost(converged_sizes(), converged_costs, 1);
    const double quadratic = ExtrapolateCost(converged_sizes(), converged_costs, 2);
    // Also where the finest grid is still half again above the limit: there the three grids can
    // happen to lie on one power of N that the finer grids leave, and the fits agree by chance
    // (at (0.18, 0.33) to 1e-5, both 2e-3 low).
    const double excess = converged_costs.back() - quadratic;
    // And where the quadratic fit lies below the least-work collisional gait, a lower bound of the
    // limit: the fits agree by chance there as well (at (0.27, 0.26) C(8), C(16), C(32) have
    // p = 1.00005 and both fits are 2.3e-4 low; with 64 and 128 added the quadratic is 1e-6 high).
    const bool below_bound = limit && quadratic < (1 - options.refine_tol) * limit->optimal_cost;
    const double scale = CostErrorScale(quadratic, base.slope);
    if (std::abs(quadratic - linear) <= options.refine_tol * scale && excess <= 0.5 * scale && !below_bound)
      break;
    const SolveRecord& finest = out.solves[out.best_per_grid.back()];
    GaitProblem fine = base;
    fine.intervals = grids.back();
    GaitProblem p = base;
    p.intervals = 2 * grids.back();
    const StartPoint start = ResampleStart(FromSolve(fine, finest), p);
    if (!SolveAndRecord(p, start, StartKind::kWarm, 0, 1, continuation, out.solves)) break;
    grids.push_back(p.intervals);
    out.best_per_grid.push_back(static_cast<int>(out.solves.size()) - 1);
    converged_grids.push_back(p.intervals);
    converged_costs.push_back(out.solves.back().cost);
  }
  // The extrapolation checks itself: where C(N) turns on the three finest grids, or its observed
  // order (T8) is below 0.5 or above 2, a coarser grid has most likely stayed above the finest's
  // branch, and the fit would mix two branches. Each coarser grid is then solved once more from the
  // finest solution, resampled onto it, and keeps the cheaper optimum. (Where instead the finest
  // grid is stuck, or the order is genuine, as for short impulsive runs, nothing cheaper is found
  // and nothing changes.)
  const bool finest_converged = !converged_grids.empty() && converged_grids.back() == grids.back();
  if (finest_converged && converged_grids.size() >= 3) {
    const std::optional<double> order = ObservedOrder(converged_sizes(), converged_costs);
    if (!LastThreeAreFlat(converged_costs) && (!order || *order < 0.5 || *order > 2)) {
      const SolveRecord& finest = out.solves[out.best_per_grid.back()];
      GaitProblem fine = base;
      fine.intervals = grids.back();
      const StartPoint from_finest = FromSolve(fine, finest);
      // One solve per coarser grid, all from the same point: independent, so in parallel.
      const int coarser = static_cast<int>(grids.size()) - 1;
      std::vector<std::vector<SolveRecord>> per_grid(coarser);
      std::vector<char> converged(coarser, 0);
      ParallelFor(coarser, options.jobs, [&](int g) {
        GaitProblem p = base;
        p.intervals = grids[g];
        converged[g] = SolveAndRecord(p, ResampleStart(from_finest, p), StartKind::kFinest, 0, 1,
                                      continuation, per_grid[g]);
      });
      for (int g = 0; g < coarser; ++g) {
        for (SolveRecord& r : per_grid[g]) out.solves.push_back(std::move(r));
        if (!converged[g]) continue;
        const int best = out.best_per_grid[g];
        if (best < 0 || out.solves.back().cost < out.solves[best].cost)
          out.best_per_grid[g] = static_cast<int>(out.solves.size()) - 1;
      }
      converged_grids.clear();
      converged_costs.clear();
      for (size_t g = 0; g < grids.size(); ++g) {
        if (out.best_per_grid[g] < 0) continue;
        converged_grids.push_back(grids[g]);
        converged_costs.push_back(out.solves[out.best_per_grid[g]].cost);
      }
    }
  }
  out.options.intervals = grids;
  // The finest grid decides the result.
  int final_index = out.best_per_grid.back();
  if (final_index < 0) {
    final_index = static_cast<int>(finest_first);
    for (size_t i = finest_first; i < out.solves.size(); ++i) {
      if (out.solves[i].max_violation < out.solves[final_index].max_violation)
        final_index = static_cast<int>(i);
    }
  }
  const SolveRecord& final_solve = out.solves[final_index];
  out.problem = base;
  out.problem.intervals = grids.back();
  out.solve_index = final_index;
  out.status = final_solve.status;
  out.z = final_solve.z;
  out.segment_starts = final_solve.segment_starts;
  out.max_violation = final_solve.max_violation;
  out.trajectory = EvaluateGait(out.problem, out.z, out.segment_starts);
  out.features = ClassifyGait(out.problem, out.trajectory);
  if (out.status == SolveStatus::kConverged && converged_grids.back() == grids.back()) {
    if (converged_grids.size() >= 2)
      out.cost_extrapolated = ExtrapolateCost(converged_sizes(), converged_costs, 1);
    if (converged_grids.size() >= 3) {
      out.cost_extrapolated_quadratic = ExtrapolateCost(converged_sizes(), converged_costs, 2);
      out.observed_order = ObservedOrder(converged_sizes(), converged_costs);
    }
    out.cost_weighted_extrapolated = out.cost_extrapolated;
    out.cost_weighted_extrapolated_quadratic = out.cost_extrapolated_quadratic;
    if (!base.unweighted()) {
      // C_w of each grid's best gait, fitted as C is (S2c: extrapolation commutes with it).
      std::vector<double> weighted;
      for (size_t g = 0; g < grids.size(); ++g) {
        if (out.best_per_grid[g] < 0) continue;
        const SolveRecord& best = out.solves[out.best_per_grid[g]];
        GaitProblem p = base;
        p.intervals = grids[g];
        weighted.push_back(EvaluateGait(p, best.z, best.segment_starts).cost_weighted);
      }
      if (weighted.size() >= 2)
        out.cost_weighted_extrapolated = ExtrapolateCost(converged_sizes(), weighted, 1);
      if (weighted.size() >= 3)
        out.cost_weighted_extrapolated_quadratic = ExtrapolateCost(converged_sizes(), weighted, 2);
    }
  }
  out.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return out;
}

}  // namespace gaitopt
