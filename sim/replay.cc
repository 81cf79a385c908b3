// Open-loop replay of a gait in MuJoCo and the Floquet multipliers of its step-to-step map
// (docs/mujoco.md).
#include <mujoco/mujoco.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <cmath>
#include <stdexcept>
#include <string>

#include "sim/sim.h"
#include "model/trajectory.h"

namespace gaitopt::sim {
namespace {

using L = DecisionLayout;

std::atomic<int> warning_count{0};

// MuJoCo's default handlers write MUJOCO_LOG.TXT and wait for Enter: errors become exceptions
// (MuJoCo is built with unwind tables on Debian), warnings are counted.
void ThrowError(const char* message) {
  throw std::runtime_error(std::string("MuJoCo: ") + message);
}
void CountWarning(const char*) {
  ++warning_count;
}

// MuJoCo 2.2 keeps activations for the last na actuators only (those with dynamics).
int ActAddress(const mjModel* m, int id) {
  return id - (m->nu - m->na);
}

// The work actuator: act' = F l', F the leg actuator's act and l' its velocity, evaluated by RK4 at
// every stage. A pure function of (m, d), so it is safe as a process-wide callback.
mjtNum WorkDynamics(const mjModel* m, const mjData* d, int) {
  return d->act[ActAddress(m, 0)] * d->actuator_velocity[0];
}

void InstallHandlers() {
  mju_user_error = ThrowError;
  mju_user_warning = CountWarning;
  mjcb_act_dyn = WorkDynamics;
}

// Indices into the model, checked once.
struct Layout {
  int qx, qy, vx, vy;  // qpos / qvel addresses of the slide joints
  int mocap;           // mocap index of the foot
  int force, work;     // act addresses of the leg force and the net leg work
};

int Id(const mjModel* m, mjtObj type, const char* name, const char* what) {
  const int id = mj_name2id(m, type, name);
  if (id < 0) throw std::runtime_error(std::string("model has no ") + what + " named '" + name + "'");
  return id;
}

Layout LayoutOf(const mjModel* m) {
  Layout l;
  const int jx = Id(m, mjOBJ_JOINT, "x", "joint"), jy = Id(m, mjOBJ_JOINT, "y", "joint");
  l.qx = m->jnt_qposadr[jx];
  l.qy = m->jnt_qposadr[jy];
  l.vx = m->jnt_dofadr[jx];
  l.vy = m->jnt_dofadr[jy];
  l.mocap = m->body_mocapid[Id(m, mjOBJ_BODY, "foot", "body")];
  if (l.mocap < 0) throw std::runtime_error("model body 'foot' is not a mocap body");
  if (Id(m, mjOBJ_ACTUATOR, "leg", "actuator") != 0)
    throw std::runtime_error("actuator 'leg' must be the first");
  if (m->actuator_dyntype[0] != mjDYN_INTEGRATOR)
    throw std::runtime_error("actuator 'leg' must be an integrator");
  if (m->na != m->nu) throw std::runtime_error("every actuator must have dynamics (an activation)");
  l.force = ActAddress(m, 0);
  const int work = Id(m, mjOBJ_ACTUATOR, "leg_work", "actuator");
  if (m->actuator_dyntype[work] != mjDYN_USER)
    throw std::runtime_error("actuator 'leg_work' must have dyntype 'user'");
  l.work = ActAddress(m, work);
  if (m->opt.gravity[0] != 0 || m->opt.gravity[1] != 0 || m->opt.gravity[2] != -1) {
    throw std::runtime_error("model gravity must be (0, 0, -1) for the units m = g = l_max = 1");
  }
  if (m->opt.integrator != mjINT_RK4) throw std::runtime_error("model integrator must be RK4");
  return l;
}

// The model's gravity and time step for one replay or sampling, restored when it ends (also by an
// exception). On a slope the replay stays in the ground's frame, as the optimizer does: MuJoCo's x
// along the ground, z normal to it, gravity (-sin G, 0, -cos G) (docs/mujoco.md, "On a slope").
class GroundGravity {
 public:
  GroundGravity(mjModel* m, const GaitProblem& problem) : m_(m), timestep_(m->opt.timestep) {
    m_->opt.gravity[0] = problem.gravity_x();
    m_->opt.gravity[2] = problem.gravity_y();
  }
  ~GroundGravity() {
    m_->opt.gravity[0] = 0;
    m_->opt.gravity[2] = -1;
    m_->opt.timestep = timestep_;
  }
  GroundGravity(const GroundGravity&) = delete;
  GroundGravity& operator=(const GroundGravity&) = delete;

 private:
  mjModel* m_;
  double timestep_;
};

// Work from the start of a step to the zero of the power, on the cubic Hermite interpolant
// W(s) = dw (3s^2 - 2s^3) + m0 (s^3 - 2s^2 + s) + m1 (s^3 - s^2), s in [0, 1], with m = p dt at the
// ends (opposite signs). W'(s) = a s^2 + b s + m0 has exactly one zero in (0, 1).
double HermiteWorkToZero(double dw, double m0, double m1) {
  const double a = -6 * dw + 3 * m0 + 3 * m1, b = 6 * dw - 4 * m0 - 2 * m1, c = m0;
  double s = -c / b;  // the linear case
  if (std::abs(a) > 1e-14 * (std::abs(b) + std::abs(c))) {
    const double root = std::sqrt(std::max(b * b - 4 * a * c, 0.0));
    const double q = -0.5 * (b + std::copysign(root, b));
    const double s1 = q / a, s2 = c / q;
    s = (s1 > 0 && s1 < 1) ? s1 : s2;
  }
  s = std::clamp(s, 0.0, 1.0);
  return dw * (3 * s * s - 2 * s * s * s) + m0 * (s * s * s - 2 * s * s + s) + m1 * (s * s * s - s * s);
}

// Steps MuJoCo over `duration` in `count` equal RK4 steps.
template <class AfterStep>
void Advance(mjModel* m, mjData* d, double duration, int count, const AfterStep& after_step) {
  m->opt.timestep = duration / count;
  for (int i = 0; i < count; ++i) {
    mj_step(m, d);
    after_step();
  }
}

// The fewest whole steps of at most max_step that cover `duration`.
int StepsOfAtMost(double duration, double max_step) {
  return std::max(1, static_cast<int>(std::ceil(duration / max_step - 1e-9)));
}

// RK4 steps of each stance grid interval (docs/mujoco.md, "Sub-steps"): at most max_step long, and
// short enough that the Hermite split of the work at a zero of the power errs by at most
// split_tolerance * work_scale. That error is dt^4 |p'''| / 384 with p''' ~ 3 F'^2 (F is linear on
// the interval and l''' ~ F'), so dt <= (128 split_tolerance work_scale)^(1/4) / sqrt|F'|.
std::vector<int> StanceSubSteps(const GaitProblem& p, const Eigen::Ref<const Eigen::VectorXd>& z,
                                double max_step, double work_scale, double split_tolerance) {
  const int n = p.intervals;
  const double stance_time = z[L::stance_time(n)];
  const double split_scale = std::pow(128 * split_tolerance * work_scale, 0.25);
  std::vector<int> steps(n);
  for (int k = 0; k < n; ++k) {
    const double h = stance_time * (p.knot_fraction(k + 1) - p.knot_fraction(k));
    // h / dt_split = sqrt(h |F_k+1 - F_k|) / split_scale: the interval's force change times its length.
    const double split_steps =
        split_scale > 0 ? std::sqrt(h * std::abs(z[L::kForce0 + k + 1] - z[L::kForce0 + k])) / split_scale
                        : 0;
    steps[k] =
        std::max(StepsOfAtMost(h, max_step), static_cast<int>(std::min(std::ceil(split_steps - 1e-9), 1e6)));
  }
  return steps;
}

struct StepOutcome {
  StepReport report;
  double end_x = 0;  // absolute x of the mass at the next touchdown
  int timesteps = 0;
  int warnings = 0;  // MuJoCo's warning counters, which mj_resetData clears
};

// One gait step from `touchdown` (relative to the foot at foot_x): stance with the knot forces of
// z, then flight with F = 0. `knots`, if given, receives the state at every grid knot.
StepOutcome SimulateStep(mjModel* m, mjData* d, const Layout& l, const GaitProblem& p,
                         const Eigen::Ref<const Eigen::VectorXd>& z, const MassState& touchdown,
                         double foot_x, const std::vector<int>& sub_steps, double max_step,
                         std::vector<MassState>* knots, std::vector<TrajectorySample>* samples = nullptr,
                         double time_offset = 0) {
  const int n = p.intervals;
  const double stance_time = z[L::stance_time(n)];
  const double flight_time = p.step_time() - stance_time;

  mj_resetData(m, d);
  d->mocap_pos[3 * l.mocap + 0] = foot_x;
  d->mocap_pos[3 * l.mocap + 1] = 0;
  d->mocap_pos[3 * l.mocap + 2] = 0;
  d->qpos[l.qx] = foot_x + touchdown.x;
  d->qpos[l.qy] = touchdown.y;
  d->qvel[l.vx] = touchdown.xdot;
  d->qvel[l.vy] = touchdown.ydot;
  d->act[l.force] = z[L::kForce0];

  StepOutcome out;
  StepReport& r = out.report;
  r.touchdown = touchdown;
  r.max_leg_length = std::hypot(touchdown.x, touchdown.y);
  r.min_leg_force = z[L::kForce0];
  r.min_height = touchdown.y;
  const auto relative = [&](double foot) {
    return MassState{d->qpos[l.qx] - foot, d->qpos[l.qy], d->qvel[l.vx], d->qvel[l.vy]};
  };
  // Leg power from the state after a step (MuJoCo's derived fields are from the last RK4 stage).
  const auto power_now = [&] {
    const double x = d->qpos[l.qx] - foot_x, y = d->qpos[l.qy];
    return d->act[l.force] * (x * d->qvel[l.vx] + y * d->qvel[l.vy]) / std::hypot(x, y);
  };
  double power = power_now(), work = 0;
  const auto sample = [&](bool stance) {
    if (samples) {
      samples->push_back(
          {time_offset + d->time, d->qpos[l.qx], d->qpos[l.qy], foot_x, stance, d->act[l.force]});
    }
  };
  sample(true);
  const auto track = [&] {
    sample(true);
    r.min_height = std::min(r.min_height, d->qpos[l.qy]);
    r.max_leg_length = std::max(r.max_leg_length, std::hypot(d->qpos[l.qx] - foot_x, d->qpos[l.qy]));
    r.min_leg_force = std::min(r.min_leg_force, d->act[l.force]);
    // Split the step's net work (exact to RK4 order) at a sign change of the power. The zero is
    // located on the cubic Hermite interpolant of the work through (W, p) at both ends of the step,
    // which leaves an O(dt^4) error in the split instead of integrating [F l']^+ through its kink.
    const double next_power = power_now(), dw = d->act[l.work] - work;
    work = d->act[l.work];
    if (power * next_power < 0) {
      const double before = HermiteWorkToZero(dw, power * m->opt.timestep, next_power * m->opt.timestep);
      (power > 0 ? r.positive_work : r.negative_work) += before;
      (next_power > 0 ? r.positive_work : r.negative_work) += dw - before;
    } else {
      (power + next_power >= 0 ? r.positive_work : r.negative_work) += dw;
    }
    power = next_power;
  };
  if (knots) knots->assign(1, touchdown);
  for (int k = 0; k < n; ++k) {
    const double h = stance_time * (p.knot_fraction(k + 1) - p.knot_fraction(k));
    d->ctrl[0] = (z[L::kForce0 + k + 1] - z[L::kForce0 + k]) / h;
    Advance(m, d, h, sub_steps[k], track);
    out.timesteps += sub_steps[k];
    if (knots) knots->push_back(relative(foot_x));
  }
  r.cost = r.positive_work / p.step_length;
  if (flight_time > 1e-12) {
    d->act[l.force] = 0;
    d->ctrl[0] = 0;
    // Ballistic: RK4 is exact on the parabola; the steps are for the samples.
    const int count = StepsOfAtMost(flight_time, max_step);
    Advance(m, d, flight_time, count, [&] {
      sample(false);
      r.min_height = std::min(r.min_height, d->qpos[l.qy]);
    });
    out.timesteps += count;
  }
  out.end_x = d->qpos[l.qx];
  for (int i = 0; i < mjNWARNING; ++i) out.warnings += d->warning[i].number;
  r.next_touchdown = relative(foot_x + p.step_length);
  r.periodicity_residual = std::max(
      {std::abs(r.next_touchdown.x - touchdown.x), std::abs(r.next_touchdown.y - touchdown.y),
       std::abs(r.next_touchdown.xdot - touchdown.xdot), std::abs(r.next_touchdown.ydot - touchdown.ydot)});
  return out;
}

// The step-to-step map in absolute coordinates s = (x, y, xdot, ydot) at touchdown, the foot
// placed at the nominal offset x - X0 (the paper's rule: the same position relative to the body).
Eigen::Vector4d StepMap(mjModel* m, mjData* d, const Layout& l, const GaitProblem& p,
                        const Eigen::Ref<const Eigen::VectorXd>& z, const Eigen::Vector4d& s,
                        const std::vector<int>& sub_steps, double max_step, int* warnings) {
  const double foot = s[0] - z[L::kX0];
  const MassState touchdown{z[L::kX0], s[1], s[2], s[3]};
  const StepOutcome o = SimulateStep(m, d, l, p, z, touchdown, foot, sub_steps, max_step, nullptr);
  *warnings += o.warnings;
  return {o.end_x, o.report.next_touchdown.y, o.report.next_touchdown.xdot, o.report.next_touchdown.ydot};
}

}  // namespace

void Model::ModelDeleter::operator()(mjModel_* m) const {
  mj_deleteModel(m);
}
void Model::DataDeleter::operator()(mjData_* d) const {
  mj_deleteData(d);
}

Model::Model(const std::string& path) {
  InstallHandlers();
  char error[1000] = "";
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof error);
  if (!m) {
    // MuJoCo's parser messages span several lines; keep the error to one.
    std::string message = error[0] ? error : "unknown error";
    std::replace(message.begin(), message.end(), '\n', ' ');
    while (!message.empty() && message.back() == ' ') message.pop_back();
    throw std::runtime_error(path + ": cannot load MJCF: " + message);
  }
  model_.reset(m);
  data_.reset(mj_makeData(m));
  try {
    LayoutOf(m);
  } catch (const std::runtime_error& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

Model::~Model() = default;

std::string Model::DefaultPath() {
  return GAITOPT_MODEL_DIR "/point_mass_leg.xml";
}

std::string MujocoVersion() {
  return mj_versionString();
}

std::vector<TrajectorySample> SampleGait(const Model& model, const GaitProblem& problem,
                                         const Eigen::Ref<const Eigen::VectorXd>& z, int steps,
                                         double timestep, const std::atomic<bool>* stop) {
  ValidateProblem(problem);
  if (z.size() != L::size(problem.intervals))
    throw std::invalid_argument("decision vector size does not match N");
  if (steps < 1) throw std::invalid_argument("steps must be at least 1");
  mjModel* m = model.model();
  mjData* d = model.data();
  const Layout l = LayoutOf(m);
  const GroundGravity ground(m, problem);
  const MassState touchdown{z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]};
  // A picture needs no more than the time step: no work sub-steps.
  const std::vector<int> sub_steps = StanceSubSteps(problem, z, timestep, 0, 0);
  std::vector<TrajectorySample> samples;
  for (int k = 0; k < steps; ++k) {
    if (StopRequested(stop)) throw Interrupted();
    SimulateStep(m, d, l, problem, z, touchdown, k * problem.step_length, sub_steps, timestep, nullptr,
                 &samples, k * problem.step_time());
  }
  return samples;
}

const char* StabilityName(Stability stability) {
  switch (stability) {
    case Stability::kStable: return "stable";
    case Stability::kNeutral: return "neutral";
    case Stability::kUnstable: return "open-loop unstable";
  }
  return "unknown";
}

ReplayReport Replay(const Model& model, const GaitProblem& problem,
                    const Eigen::Ref<const Eigen::VectorXd>& z, const ReplayOptions& options) {
  ValidateProblem(problem);
  if (z.size() != L::size(problem.intervals))
    throw std::invalid_argument("decision vector size does not match N");
  if (!(options.timestep > 0) || !std::isfinite(options.timestep)) {
    throw std::invalid_argument("timestep must be finite and positive");
  }
  if (options.steps < 1) throw std::invalid_argument("steps must be at least 1");
  mjModel* m = model.model();
  mjData* d = model.data();
  const Layout l = LayoutOf(m);
  const GroundGravity ground(m, problem);
  warning_count = 0;

  ReplayReport report;
  const GaitTrajectory exact = EvaluateGait(problem, z);
  // The work scale of the split tolerance: the mean of W+ and |W-| (W+ = -W- on level ground).
  const double work_scale = 0.5 * (exact.positive_work - exact.negative_work);
  const std::vector<int> sub_steps =
      StanceSubSteps(problem, z, options.timestep, work_scale, options.split_tolerance);
  const MassState periodic{z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]};
  MassState touchdown = periodic;
  double foot = 0;
  int mujoco_warnings = 0;
  // The first step at which the replay leaves the model's validity, per kind (-1: never).
  int long_leg_step = -1, below_ground_step = -1, divergence_step = -1;
  double deviation = 0, divergence = 0;
  for (int step = 0; step < options.steps; ++step) {
    if (StopRequested(options.stop)) throw Interrupted();
    StepOutcome o = SimulateStep(m, d, l, problem, z, touchdown, foot, sub_steps, options.timestep,
                                 step == 0 ? &report.stance_knots : nullptr);
    if (step == 0) report.timestep_count = o.timesteps;
    mujoco_warnings += o.warnings;
    const StepReport& s = o.report;
    if (long_leg_step < 0 && s.max_leg_length > 1 + options.leg_length_tolerance) long_leg_step = step;
    if (below_ground_step < 0 && s.min_height < 0) below_ground_step = step;
    deviation = std::max({std::abs(s.touchdown.y - periodic.y), std::abs(s.touchdown.xdot - periodic.xdot),
                          std::abs(s.touchdown.ydot - periodic.ydot)});
    if (divergence_step < 0 && deviation > options.divergence_tolerance) {
      divergence_step = step;
      divergence = deviation;
    }
    report.steps.push_back(s);
    // Next foot at the same position relative to the body as at the start.
    foot = o.end_x - z[L::kX0];
    touchdown = {z[L::kX0], s.next_touchdown.y, s.next_touchdown.xdot, s.next_touchdown.ydot};
  }
  // The arrival after the last step is a touchdown too (of step steps + 1, 1-based): a one-step
  // replay can diverge there and nowhere else.
  deviation = std::max({std::abs(touchdown.y - periodic.y), std::abs(touchdown.xdot - periodic.xdot),
                        std::abs(touchdown.ydot - periodic.ydot)});
  if (divergence_step < 0 && deviation > options.divergence_tolerance) {
    divergence_step = options.steps;
    divergence = deviation;
  }
  const StepReport& first = report.steps.front();
  report.periodicity_residual = first.periodicity_residual;
  report.cost_mujoco = first.cost;
  report.cost_optimizer = exact.cost;
  // Relative to C, or on a slope to the lift sin G if larger (a passive walk has C = 0).
  report.work_relative_error = std::abs(report.cost_mujoco - report.cost_optimizer) /
                               std::max(CostErrorScale(report.cost_optimizer, problem.slope), 1e-300);
  // The leg's net work per step is the lift D sin G of a periodic gait (docs/collisional.md, S2a).
  report.net_work = first.positive_work + first.negative_work;
  report.net_work_residual = std::abs(report.net_work - problem.step_length * std::sin(problem.slope));
  report.max_leg_length = first.max_leg_length;
  report.min_leg_force = first.min_leg_force;
  report.min_height = first.min_height;
  for (const StepReport& s : report.steps) {
    report.max_leg_length = std::max(report.max_leg_length, s.max_leg_length);
    report.min_leg_force = std::min(report.min_leg_force, s.min_leg_force);
    report.min_height = std::min(report.min_height, s.min_height);
  }
  report.smallest_timestep = options.timestep;
  const double stance_time = z[L::stance_time(problem.intervals)];
  for (int k = 0; k < problem.intervals; ++k) {
    const double h = stance_time * (problem.knot_fraction(k + 1) - problem.knot_fraction(k));
    report.smallest_timestep = std::min(report.smallest_timestep, h / sub_steps[k]);
  }

  if (options.floquet) {
    // Central differences of the one-step map at the periodic orbit.
    const Eigen::Vector4d s0(z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]);
    Eigen::Matrix4d jacobian;
    for (int j = 0; j < 4; ++j) {
      Eigen::Vector4d plus = s0, minus = s0;
      plus[j] += options.floquet_perturbation;
      minus[j] -= options.floquet_perturbation;
      jacobian.col(j) = (StepMap(m, d, l, problem, z, plus, sub_steps, options.timestep, &mujoco_warnings) -
                         StepMap(m, d, l, problem, z, minus, sub_steps, options.timestep, &mujoco_warnings)) /
                        (2 * options.floquet_perturbation);
    }
    report.monodromy = jacobian;
    const Eigen::EigenSolver<Eigen::Matrix4d> eig(jacobian);
    std::vector<std::complex<double>> mu(eig.eigenvalues().data(), eig.eigenvalues().data() + 4);
    // Trivial multiplier first (closest to 1), the rest by decreasing modulus.
    std::sort(mu.begin(), mu.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
    const auto trivial = std::min_element(
        mu.begin(), mu.end(), [](auto a, auto b) { return std::abs(a - 1.0) < std::abs(b - 1.0); });
    std::rotate(mu.begin(), trivial, trivial + 1);
    report.floquet_multipliers = mu;
    // A perturbation of the touchdown state grows by the largest non-trivial |multiplier| per step.
    report.growth_per_step = std::abs(mu[1]);
    report.stability = report.growth_per_step > 1 + options.neutral_tolerance   ? Stability::kUnstable
                       : report.growth_per_step < 1 - options.neutral_tolerance ? Stability::kStable
                                                                                : Stability::kNeutral;
  }
  report.mujoco_warnings = std::max(mujoco_warnings, warning_count.load());

  // Warnings in words, each naming the first gait step (1-based) where it happened, in step order.
  std::vector<std::pair<int, std::string>> warnings;
  char line[320];
  const auto warn = [&](int step, const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, step + 1, args...);
    warnings.emplace_back(step, line);
  };
  if (divergence_step >= 0) {
    warn(divergence_step,
         "step %d: the touchdown state departs from the periodic orbit by %.2g (> %g; %.3g at the last "
         "touchdown): the open-loop replay diverges, and the steps from here on are not the gait",
         divergence, options.divergence_tolerance, deviation);
  }
  if (long_leg_step >= 0) {
    warn(long_leg_step, "step %d: the stance leg is longer than l_max = 1 (by %.2g): outside the model",
         report.steps[long_leg_step].max_leg_length - 1);
  }
  if (below_ground_step >= 0) {
    warn(below_ground_step, "step %d: the mass goes below the ground (height %.3g): outside the model",
         report.steps[below_ground_step].min_height);
  }
  // The agreement a replay at the default step reaches on every converged gait (docs/mujoco.md).
  const GaitTrajectory& g = exact;
  const double optimizer_residual =
      std::max({std::abs(g.touchdown_next.x - z[L::kX0] - problem.step_length),
                std::abs(g.touchdown_next.y - z[L::kY0]), std::abs(g.touchdown_next.xdot - z[L::kXdot0]),
                std::abs(g.touchdown_next.ydot - z[L::kYdot0])});
  const bool gait_misses = optimizer_residual > kPeriodicityAgreement;
  if (report.work_relative_error > kWorkAgreement && !gait_misses) {
    warn(0,
         "step %d: the work agrees with the optimizer to %.2g only (> %g): timestep %g is too coarse for "
         "this gait",
         report.work_relative_error, kWorkAgreement, options.timestep);
  }
  if (report.net_work_residual > kWorkAgreement * std::max(work_scale, 1e-300) && !gait_misses) {
    warn(0, "step %d: the net leg work %.9g misses the lift D sin G = %.9g by %.2g", report.net_work,
         problem.step_length * std::sin(problem.slope), report.net_work_residual);
  }
  if (report.periodicity_residual > kPeriodicityAgreement) {
    if (gait_misses) {
      warn(
          0,
          "step %d: periodicity residual %.2g; the optimizer's own single shot of z misses by %.2g: z is not "
          "periodic by itself (a gait held with segment_starts is not, docs/transcription.md)",
          report.periodicity_residual, optimizer_residual);
    } else {
      warn(0, "step %d: periodicity residual %.2g (> %g): timestep %g is too coarse for this gait",
           report.periodicity_residual, kPeriodicityAgreement, options.timestep);
    }
  }
  std::stable_sort(warnings.begin(), warnings.end(),
                   [](const auto& a, const auto& b) { return a.first < b.first; });
  for (auto& w : warnings) report.warnings.push_back(std::move(w.second));
  if (report.mujoco_warnings > 0) {
    report.warnings.push_back("MuJoCo raised " + std::to_string(report.mujoco_warnings) + " warning(s)");
  }
  return report;
}

}  // namespace gaitopt::sim
