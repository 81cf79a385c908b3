#include "model/stance.h"

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdint>
#include <limits>

#include "model/dynamics.h"

namespace gaitopt::stance {
namespace {

namespace odeint = boost::numeric::odeint;

// Initial step in normalised time; the controller adapts it at once.
constexpr double kFirstStep = 0.05;

// Right-hand side of eq. (1) in normalised time, with the smoothed power integrand and the forward
// sensitivity equations dS/dsigma = h (A S + B) + f e_h^T (docs/transcription.md, eq. T4-T5).
struct SensitivityRhs {
  const IntervalParams& p;

  void operator()(const SensitivityState& y, SensitivityState& dy, double sigma) const {
    const double h = p.h;
    const double x = y[0], yy = y[1], vx = y[2], vy = y[3];
    const double force = IntervalForce(p.force_a, p.force_b, sigma);
    const LegGeometry leg = Leg(x, yy, vx, vy);
    const double il = leg.inverse_length;
    const double il3 = il / leg.length_squared;
    const double ex = leg.ex, ey = leg.ey;  // unit vector from foot to mass

    // f(u, F): eq. (1).
    const std::array<double, 4> f = StanceRhs(leg, vx, vy, force, p.gravity.x, p.gravity.y);
    // A = df/du: only the acceleration rows depend on the position.
    const double axx = force * yy * yy * il3, axy = -force * x * yy * il3;
    const double ayx = axy, ayy = force * x * x * il3;

    // Leg power p = F l' and its smoothed positive part s = (p + sqrt(p^2 + delta^2) - delta) / 2.
    // With a series tendon the muscle's, p = F (l' + c_t), c_t = F'/k = (F_b - F_a) / (h k) (T13).
    const double ldot = leg.speed;
    const bool tendon = p.inverse_stiffness != 0;
    const double tendon_speed = tendon ? (p.force_b - p.force_a) * p.inverse_stiffness / h : 0.0;
    const SmoothedPower smoothed =
        SmoothPositivePart(tendon ? force * (ldot + tendon_speed) : force * ldot, p.delta);
    const double s = smoothed.value, s_p = smoothed.d_power, s_delta = smoothed.d_delta;
    // dp/du = F dl'/du; dp/dF = l'.
    const double dp[4] = {force * (vx * il - ldot * x * il * il), force * (vy * il - ldot * yy * il * il),
                          force * ex, force * ey};

    for (int i = 0; i < 4; ++i) dy[i] = h * f[i];
    dy[4] = h * s;

    const double dforce[kColumns] = {0, 0, 0, 0, 1.0 - sigma, sigma, 0};
    for (int j = 0; j < kColumns; ++j) {
      const double* col = &y[5 + 4 * j];
      double* dcol = &dy[5 + 4 * j];
      dcol[0] = h * col[2];
      dcol[1] = h * col[3];
      dcol[2] = h * (axx * col[0] + axy * col[1] + ex * dforce[j]);
      dcol[3] = h * (ayx * col[0] + ayy * col[1] + ey * dforce[j]);
      const double dp_col = dp[0] * col[0] + dp[1] * col[1] + dp[2] * col[2] + dp[3] * col[3];
      dy[5 + 4 * kColumns + j] = h * s_p * (dp_col + ldot * dforce[j]);
    }
    if (tendon) {
      // The tendon's share of dp: c_t dF, and c_t's own dependence on F_a, F_b (-+ 1/(h k)) and h
      // (-c_t/h, the explicit term of the h column).
      const double per_force = force * p.inverse_stiffness / h;
      double* dw = &dy[5 + 4 * kColumns];
      dw[4] += h * s_p * (tendon_speed * dforce[4] - per_force);
      dw[5] += h * s_p * (tendon_speed * dforce[5] + per_force);
      dw[6] -= s_p * force * tendon_speed;
    }
    // The explicit dependence on h: u' = h f and w' = h s(p, c h).
    double* dh = &dy[5 + 4 * 6];
    for (int i = 0; i < 4; ++i) dh[i] += f[i];
    dy[5 + 4 * kColumns + 6] += s + h * s_delta * p.delta_per_h;
  }
};

// Unsmoothed state and net work: (x, y, xdot, ydot, w) with w' = h F l' (h F (l' + F'/k) with a
// series tendon).
using ExactState = std::array<double, 5>;

struct ExactRhs {
  double force_a, force_b, h;
  Gravity gravity;
  // F'/k of a series tendon of stiffness k: the muscle's length changes at l' + F'/k, and its power
  // is F (l' + F'/k); 0 for the paper's rigid leg, whose numbers it leaves bit for bit.
  double muscle_speed = 0;

  void operator()(const ExactState& y, ExactState& dy, double sigma) const {
    const double force = force_a * (1.0 - sigma) + force_b * sigma;
    const double l = std::hypot(y[0], y[1]);
    dy[0] = h * y[2];
    dy[1] = h * y[3];
    dy[2] = h * force * y[0] / l + h * gravity.x;  // as on level ground, bit for bit, at G = 0
    dy[3] = h * (gravity.y + force * y[1] / l);
    dy[4] = h * force * (y[0] * y[2] + y[1] * y[3]) / l;
    if (muscle_speed != 0) dy[4] += h * force * muscle_speed;
  }
};

// Leg speed l' = (x xdot + y ydot) / l.
double LegSpeed(const ExactState& y) {
  return (y[0] * y[2] + y[1] * y[3]) / std::hypot(y[0], y[1]);
}

// The speed whose sign, with F's, is the power's: l', or the muscle's l' + F'/k.
double PowerSpeed(const ExactRhs& rhs, const ExactState& y) {
  return rhs.muscle_speed == 0 ? LegSpeed(y) : LegSpeed(y) + rhs.muscle_speed;
}

int Sign(double v) {
  return (v > 0) - (v < 0);
}

// Step-size control: the state and the work at kTolerance, the sensitivities at a looser
// kSensitivityTolerance. Controlling all 40 components at 1e-12 costs three times as many steps
// for gradients far more accurate than SLSQP can use; the gradient test checks 1e-6 relative.
constexpr double kSensitivityTolerance = 1e-9;

struct StateErrorChecker {
  using value_type = double;
  using algebra_type = odeint::array_algebra;
  using operations_type = odeint::default_operations;

  // The tolerances' multiple this checker controls to: 1 for the adaptive integration,
  // kAdaptFraction where a step sequence is adapted for replay.
  double fraction = 1.0;

  template <class State, class Deriv, class Err, class Time>
  double error(algebra_type&, const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    double worst = 0;
    for (size_t i = 0; i < x_old.size(); ++i) {
      const double tol = i < 5 ? kTolerance : kSensitivityTolerance;
      const double scale = tol * (1.0 + std::abs(x_old[i]) + std::abs(dt) * std::abs(dxdt_old[i]));
      worst = std::max(worst, std::abs(x_err[i]) / scale);
    }
    return worst / fraction;
  }
};

using SensitivityStepper = odeint::runge_kutta_dopri5<SensitivityState>;

// The initial conditions of the sensitivities: S = [I 0], s_w = 0, w = 0.
void InitialSensitivities(SensitivityState& y) {
  for (int i = 4; i < kSensitivityState; ++i) y[i] = 0.0;
  for (int j = 0; j < 4; ++j) y[5 + 4 * j + j] = 1.0;
}

template <class State, class Rhs>
void IntegrateTo(const Rhs& rhs, State& y, double from, double to) {
  auto stepper = odeint::make_controlled(kTolerance, kTolerance, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_adaptive(stepper, rhs, y, from, to, std::min(kFirstStep, to - from));
}

// l'' = F + g.e + (|v|^2 - l'^2)/l: the radial component of the acceleration in eq. (1) (g.e = -y/l
// on level ground, e the unit vector from the foot to the mass) plus the centripetal term.
double LegAcceleration(const ExactRhs& rhs, const ExactState& y, double sigma) {
  const double l = std::hypot(y[0], y[1]);
  const double leg_speed = LegSpeed(y);
  const double force = rhs.force_a * (1.0 - sigma) + rhs.force_b * sigma;
  return force + (rhs.gravity.x * y[0] + rhs.gravity.y * y[1]) / l +
         (y[2] * y[2] + y[3] * y[3] - leg_speed * leg_speed) / l;
}

// Integrates [from, to] of one interval, on which F has the sign `force_sign` (it may vanish at an
// end), so that the power F l' changes sign only where l' does. Each step is split at the zeros of
// l' inside it, located by TOMS 748 on a re-integration from the step start: one where l' changes
// sign between the step ends; two where it keeps its sign at the ends but its extremum inside the
// step (a zero of l'') lies across zero. The pieces go to W+ or W-.
void IntegratePiece(const ExactRhs& rhs, int force_sign, double from, double to, ExactState& y,
                    ExactWork& work) {
  const auto add = [&work](double w, int sign) { (sign >= 0 ? work.positive : work.negative) += w; };
  auto stepper = odeint::make_controlled(kTolerance, kTolerance, odeint::runge_kutta_dopri5<ExactState>());
  double sigma = from, dsigma = std::min(kFirstStep, to - from);
  double leg_speed = PowerSpeed(rhs, y);
  while (sigma < to) {
    dsigma = std::min(dsigma, to - sigma);
    const ExactState start = y;
    const double sigma_start = sigma;
    if (stepper.try_step(rhs, y, sigma, dsigma) != odeint::success) continue;
    const double leg_speed_end = PowerSpeed(rhs, y);
    const auto state_at = [&](double s) {
      ExactState ys = start;
      if (s > sigma_start) IntegrateTo(rhs, ys, sigma_start, s);
      return ys;
    };
    // An error d sigma in a root changes the split by O(p' d sigma^2), so 40 bits are plenty.
    const auto root = [](const auto& f, double a, double b, double fa, double fb) {
      std::uintmax_t iterations = 60;
      const auto bracket = boost::math::tools::toms748_solve(
          f, a, b, fa, fb, boost::math::tools::eps_tolerance<double>(40), iterations);
      return 0.5 * (bracket.first + bracket.second);
    };
    const auto leg_speed_at = [&](double s) { return PowerSpeed(rhs, state_at(s)); };
    std::array<double, 2> zeros{};
    std::array<int, 3> signs{};
    int count = 0;
    if (leg_speed * leg_speed_end < 0.0) {
      zeros[count++] = root(leg_speed_at, sigma_start, sigma, leg_speed, leg_speed_end);
      signs = {Sign(leg_speed), Sign(leg_speed_end), 0};
    } else {
      const int sign = Sign(leg_speed + leg_speed_end);
      signs = {sign, -sign, sign};
      const double acceleration = LegAcceleration(rhs, start, sigma_start);
      const double acceleration_end = LegAcceleration(rhs, y, sigma);
      if (acceleration * acceleration_end < 0.0) {
        const auto acceleration_at = [&](double s) { return LegAcceleration(rhs, state_at(s), s); };
        const double extremum = root(acceleration_at, sigma_start, sigma, acceleration, acceleration_end);
        const double leg_speed_extremum = leg_speed_at(extremum);
        if (leg_speed_extremum * sign < 0.0) {
          zeros[count++] = root(leg_speed_at, sigma_start, extremum, leg_speed, leg_speed_extremum);
          zeros[count++] = root(leg_speed_at, extremum, sigma, leg_speed_extremum, leg_speed_end);
        }
      }
    }
    double w = start[4];
    for (int i = 0; i < count; ++i) {
      const double w_zero = state_at(zeros[i])[4];
      add(w_zero - w, force_sign * signs[i]);
      w = w_zero;
    }
    add(y[4] - w, force_sign * signs[count]);
    leg_speed = leg_speed_end;
  }
}

}  // namespace

void IntegrateWithSensitivities(const IntervalParams& params, SensitivityState& y) {
  InitialSensitivities(y);
  odeint::controlled_runge_kutta<SensitivityStepper, StateErrorChecker> stepper{StateErrorChecker()};
  odeint::integrate_adaptive(stepper, SensitivityRhs{params}, y, 0.0, 1.0, kFirstStep);
}

void AdaptWithSensitivities(const IntervalParams& params, SensitivityState& y, StepSequence& steps) {
  InitialSensitivities(y);
  steps.clear();
  odeint::controlled_runge_kutta<SensitivityStepper, StateErrorChecker> stepper{
      StateErrorChecker{kAdaptFraction}};
  const SensitivityRhs rhs{params};
  // odeint's integrate_adaptive for a controlled stepper, step by step, keeping the accepted steps.
  constexpr double kEnd = 1.0;
  double sigma = 0.0, dsigma = kFirstStep;
  while (kEnd - sigma > std::numeric_limits<double>::epsilon()) {
    if (sigma + dsigma - kEnd > std::numeric_limits<double>::epsilon()) dsigma = kEnd - sigma;
    odeint::failed_step_checker fail_checker;
    for (;;) {
      const double tried = dsigma;
      if (stepper.try_step(rhs, y, sigma, dsigma) == odeint::success) {
        steps.push_back(tried);
        break;
      }
      fail_checker();
    }
  }
}

double ReplayWithSensitivities(const IntervalParams& params, const StepSequence& steps, SensitivityState& y) {
  InitialSensitivities(y);
  SensitivityStepper stepper;
  const SensitivityRhs rhs{params};
  odeint::array_algebra algebra;
  SensitivityState dydsigma, next, next_dydsigma, error;
  rhs(y, dydsigma, 0.0);
  double sigma = 0.0, worst = 0.0;
  for (const double dsigma : steps) {
    stepper.do_step(rhs, y, dydsigma, sigma, next, next_dydsigma, dsigma, error);
    worst = std::max(worst, StateErrorChecker().error(algebra, y, dydsigma, error, dsigma));
    y = next;
    dydsigma = next_dydsigma;
    sigma += dsigma;
  }
  return worst;
}

bool IntegrateSmooth(const IntervalParams& params, SensitivityState& y, StepSequence& steps) {
  const SensitivityState start = y;
  if (!steps.empty() && ReplayWithSensitivities(params, steps, y) <= kReplayErrorLimit) return false;
  y = start;
  AdaptWithSensitivities(params, y, steps);
  return true;
}

ExactWork IntegrateExact(double force_a, double force_b, double h, Gravity gravity, std::array<double, 4>& u,
                         double tendon_stiffness) {
  // The muscle's speed offset F'/k, F' = (F_b - F_a)/h on the interval; 0 for a rigid tendon.
  const double muscle_speed =
      std::isinf(tendon_stiffness) ? 0.0 : (force_b - force_a) / (h * tendon_stiffness);
  const ExactRhs rhs{force_a, force_b, h, gravity, muscle_speed};
  ExactState y = {u[0], u[1], u[2], u[3], 0.0};
  ExactWork work;
  // The power F l' vanishes where F does, which can be a step end (F_k = 0 at a knot, as at the
  // end of a heel-strike spike) where no sign test on the power can see it: split F's sign off.
  if (Sign(force_a) * Sign(force_b) < 0) {
    const double zero = force_a / (force_a - force_b);
    IntegratePiece(rhs, Sign(force_a), 0.0, zero, y, work);
    IntegratePiece(rhs, Sign(force_b), zero, 1.0, y, work);
  } else {
    IntegratePiece(rhs, Sign(force_a + force_b), 0.0, 1.0, y, work);
  }
  for (int i = 0; i < 4; ++i) u[i] = y[i];
  return work;
}

}  // namespace gaitopt::stance
