// One gait step in MuJoCo: the mass placed at touchdown, the stance's grid intervals in whole RK4
// steps with the work split at the power's zeros, the ballistic flight (docs/mujoco.md).
#include "sim/step.h"

#include <algorithm>
#include <cmath>

namespace gaitopt::sim {
namespace {

using L = DecisionLayout;

// Steps MuJoCo over `duration` in `count` equal RK4 steps.
template <class AfterStep>
void Advance(mjModel* m, mjData* d, double duration, int count, const AfterStep& after_step) {
  m->opt.timestep = duration / count;
  for (int i = 0; i < count; ++i) {
    mj_step(m, d);
    after_step();
  }
}

// The mass at `touchdown` relative to the foot at foot_x, the leg force at its first knot value.
void PlaceAtTouchdown(const Workspace& w, const MassState& touchdown, double foot_x, double force0) {
  mjData* d = w.d();
  const Layout& l = w.layout();
  mj_resetData(w.m(), d);
  d->mocap_pos[3 * l.mocap + 0] = foot_x;
  d->mocap_pos[3 * l.mocap + 1] = 0;
  d->mocap_pos[3 * l.mocap + 2] = 0;
  d->qpos[l.qx] = foot_x + touchdown.x;
  d->qpos[l.qy] = touchdown.y;
  d->qvel[l.vx] = touchdown.xdot;
  d->qvel[l.vy] = touchdown.ydot;
  d->act[l.force] = force0;
}

MassState Relative(const Workspace& w, double foot) {
  const mjData* d = w.d();
  const Layout& l = w.layout();
  return MassState{d->qpos[l.qx] - foot, d->qpos[l.qy], d->qvel[l.vx], d->qvel[l.vy]};
}

// Leg power from the state after a step (MuJoCo's derived fields are from the last RK4 stage).
double LegPower(const Workspace& w, double foot_x) {
  const mjData* d = w.d();
  const Layout& l = w.layout();
  const double x = d->qpos[l.qx] - foot_x, y = d->qpos[l.qy];
  return d->act[l.force] * (x * d->qvel[l.vx] + y * d->qvel[l.vy]) / std::hypot(x, y);
}

// Splits the step's net work (exact to RK4 order) at a sign change of the power. The zero is
// located on the cubic Hermite interpolant of the work through (W, p) at both ends of the step,
// which leaves an O(dt^4) error in the split instead of integrating [F l']^+ through its kink.
class WorkSplit {
 public:
  explicit WorkSplit(double power) : power_(power) {}

  // After an RK4 step of dt with power `next_power` and net work `next_work` at its end; the
  // parts go to `positive` and `negative`.
  void Add(double next_power, double next_work, double dt, double& positive, double& negative) {
    const double dw = next_work - work_;
    work_ = next_work;
    if (power_ * next_power < 0) {
      const double before = HermiteWorkToZero(dw, power_ * dt, next_power * dt);
      (power_ > 0 ? positive : negative) += before;
      (next_power > 0 ? positive : negative) += dw - before;
    } else {
      (power_ + next_power >= 0 ? positive : negative) += dw;
    }
    power_ = next_power;
  }

  // The power jumps where the interpolant does not: the muscle's F'/k at a knot of the force.
  void Restart(double power) { power_ = power; }

 private:
  double power_, work_ = 0;
};

}  // namespace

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

int StepsOfAtMost(double duration, double max_step) {
  return std::max(1, static_cast<int>(std::ceil(duration / max_step - 1e-9)));
}

// The split's error at a zero is dt^4 |p'''| / 384 with p''' ~ 3 F'^2 (F is linear on the interval
// and l''' ~ F'), so dt <= (128 split_tolerance work_scale)^(1/4) / sqrt|F'|.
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

StepOutcome StepSimulator::Step(const MassState& touchdown, double foot_x, std::vector<MassState>* knots,
                                std::vector<TrajectorySample>* samples, double time_offset) const {
  const int n = p_.intervals;
  const double stance_time = z_[L::stance_time(n)];
  const double flight_time = p_.step_time() - stance_time;
  mjModel* m = w_.m();
  mjData* d = w_.d();
  const Layout& l = w_.layout();
  PlaceAtTouchdown(w_, touchdown, foot_x, z_[L::kForce0]);

  StepOutcome out;
  StepReport& r = out.report;
  r.touchdown = touchdown;
  r.max_leg_length = std::hypot(touchdown.x, touchdown.y);
  r.min_leg_force = z_[L::kForce0];
  r.min_height = touchdown.y;
  WorkSplit split(LegPower(w_, foot_x));
  // The muscle's power F (l' + F'/k) and net work W + (F^2 - F_0^2)/(2k), the integral of F F'/k
  // exact as F is linear on each interval (T13).
  const bool tendon = !p_.rigid_tendon();
  const double compliance = p_.tendon_compliance(), force0 = z_[L::kForce0];
  const auto muscle_power = [&] { return LegPower(w_, foot_x) + d->act[l.force] * d->ctrl[0] * compliance; };
  const auto muscle_work = [&] {
    return d->act[l.work] + 0.5 * compliance * (d->act[l.force] * d->act[l.force] - force0 * force0);
  };
  WorkSplit muscle(0);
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
    split.Add(LegPower(w_, foot_x), d->act[l.work], m->opt.timestep, r.positive_work, r.negative_work);
    if (tendon)
      muscle.Add(muscle_power(), muscle_work(), m->opt.timestep, r.muscle_positive_work,
                 r.muscle_negative_work);
  };
  if (knots) knots->assign(1, touchdown);
  for (int k = 0; k < n; ++k) {
    const double h = stance_time * (p_.knot_fraction(k + 1) - p_.knot_fraction(k));
    d->ctrl[0] = (z_[L::kForce0 + k + 1] - z_[L::kForce0 + k]) / h;
    if (tendon) muscle.Restart(muscle_power());
    Advance(m, d, h, sub_steps_[k], track);
    out.timesteps += sub_steps_[k];
    if (knots) knots->push_back(Relative(w_, foot_x));
  }
  if (tendon) {
    // The spring loaded through the muscle at touchdown and unloaded at liftoff.
    r.muscle_positive_work += 0.5 * compliance * force0 * force0;
    r.muscle_negative_work -= 0.5 * compliance * d->act[l.force] * d->act[l.force];
  } else {
    r.muscle_positive_work = r.positive_work;
    r.muscle_negative_work = r.negative_work;
  }
  r.cost = r.muscle_positive_work / p_.step_length;
  if (flight_time > 1e-12) {
    d->act[l.force] = 0;
    d->ctrl[0] = 0;
    // Ballistic: RK4 is exact on the parabola; the steps are for the samples.
    const int count = StepsOfAtMost(flight_time, max_step_);
    Advance(m, d, flight_time, count, [&] {
      sample(false);
      r.min_height = std::min(r.min_height, d->qpos[l.qy]);
    });
    out.timesteps += count;
  }
  out.end_x = d->qpos[l.qx];
  out.warnings = MujocoWarnings(d);
  r.next_touchdown = Relative(w_, foot_x + p_.step_length);
  r.periodicity_residual = std::max(
      {std::abs(r.next_touchdown.x - touchdown.x), std::abs(r.next_touchdown.y - touchdown.y),
       std::abs(r.next_touchdown.xdot - touchdown.xdot), std::abs(r.next_touchdown.ydot - touchdown.ydot)});
  return out;
}

Eigen::Vector4d StepSimulator::Map(const Eigen::Vector4d& s, int* warnings) const {
  const double foot = s[0] - z_[L::kX0];
  const MassState touchdown{z_[L::kX0], s[1], s[2], s[3]};
  const StepOutcome o = Step(touchdown, foot, nullptr);
  *warnings += o.warnings;
  return {o.end_x, o.report.next_touchdown.y, o.report.next_touchdown.xdot, o.report.next_touchdown.ydot};
}

}  // namespace gaitopt::sim
