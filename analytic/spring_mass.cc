// The spring-mass gaits (docs/tendon.md, "Spring-mass gaits"): the leg a linear spring of rest length
// L0, the stance integrated from mid-stance to liftoff and mirrored, the mid-stance state found by
// Newton's method on the period and the step.
#include "analytic/spring_mass.h"

#include <Eigen/Dense>
#include <array>
#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdint>
#include <functional>

namespace gaitopt {
namespace {

namespace odeint = boost::numeric::odeint;
using State = std::array<double, 4>;  // x, y, xdot, ydot relative to the foot

// Eq. (1) with the spring's force F = k (L0 - l).
struct SpringRhs {
  double stiffness, rest_length;
  void operator()(const State& s, State& ds, double) const {
    const double l = std::hypot(s[0], s[1]);
    const double force = stiffness * (rest_length - l);
    ds = {s[2], s[3], force * s[0] / l, force * s[1] / l - 1};
  }
};

// The half stance from mid-stance (0, y_m) at (u, 0) until the leg is L0 long again.
struct HalfStance {
  bool ok = false;
  double time = 0;
  State liftoff{};
};

constexpr double kTolerance = 1e-12;
constexpr double kLongestHalfStance = 20;
constexpr int kMostSteps = 100000;

HalfStance IntegrateHalfStance(double stiffness, double rest_length, double bottom, double speed) {
  HalfStance out;
  if (!(bottom > 0 && bottom < rest_length)) return out;
  const SpringRhs rhs{stiffness, rest_length};
  auto stepper = odeint::make_dense_output(kTolerance, kTolerance, odeint::runge_kutta_dopri5<State>());
  stepper.initialize(State{0, bottom, speed, 0}, 0.0, 1e-3);
  const auto excess = [&](const State& s) { return std::hypot(s[0], s[1]) - rest_length; };
  for (int steps = 0; stepper.current_time() < kLongestHalfStance && steps < kMostSteps; ++steps) {
    stepper.do_step(rhs);
    if (stepper.current_state()[1] <= 0) return out;
    if (excess(stepper.current_state()) < 0) continue;
    State s;
    const auto f = [&](double t) {
      stepper.calc_state(t, s);
      return excess(s);
    };
    // The step's start lay inside L0 as stored; on the dense output it may round to L0 itself for a
    // very stiff spring (k = 1e12: a compression of 1e-12), which is no bracket: no gait found.
    const double before = f(stepper.previous_time()), after = f(stepper.current_time());
    if (!(before < 0 && after >= 0)) return out;
    std::uintmax_t iterations = 100;
    const auto bracket =
        boost::math::tools::toms748_solve(f, stepper.previous_time(), stepper.current_time(), before, after,
                                          boost::math::tools::eps_tolerance<double>(52), iterations);
    out.time = 0.5 * (bracket.first + bracket.second);
    stepper.calc_state(out.time, out.liftoff);
    out.ok = true;
    return out;
  }
  return out;
}

// Newton's method with a forward-difference Jacobian and a halving line search; nullopt unless
// |residual| < 1e-10 within 60 iterations.
std::optional<Eigen::VectorXd> Newton(
    const std::function<std::optional<Eigen::VectorXd>(const Eigen::VectorXd&)>& r, Eigen::VectorXd x) {
  std::optional<Eigen::VectorXd> fx = r(x);
  for (int iteration = 0; fx && iteration < 60; ++iteration) {
    if (fx->norm() < 1e-10) return x;
    Eigen::MatrixXd jacobian(fx->size(), x.size());
    for (int j = 0; j < x.size(); ++j) {
      Eigen::VectorXd xj = x;
      const double step = 1e-7 * (1 + std::abs(x[j]));
      xj[j] += step;
      const std::optional<Eigen::VectorXd> fj = r(xj);
      if (!fj) return std::nullopt;
      jacobian.col(j) = (*fj - *fx) / step;
    }
    const Eigen::VectorXd dx = jacobian.colPivHouseholderQr().solve(-*fx);
    double alpha = 1;
    std::optional<Eigen::VectorXd> next;
    for (; alpha > 1e-4; alpha *= 0.5) {
      next = r(x + alpha * dx);
      if (next && next->norm() < fx->norm()) break;
    }
    if (alpha <= 1e-4) return std::nullopt;
    x += alpha * dx;
    fx = next;
  }
  return std::nullopt;
}

SpringMassGait FromMidStance(double stiffness, double rest_length, double bottom, double speed) {
  const HalfStance half = IntegrateHalfStance(stiffness, rest_length, bottom, speed);
  SpringMassGait g;
  g.rest_length = rest_length;
  const State& s = half.liftoff;
  g.touchdown = {-s[0], s[1], s[2], -s[3]};
  g.stance_time = 2 * half.time;
  g.flight_time = 2 * std::max(s[3], 0.0);
  g.bottom_height = bottom;
  g.bottom_speed = speed;
  g.peak_force = stiffness * (rest_length - bottom);
  g.leg_positive_work = 0.5 * stiffness * (rest_length - bottom) * (rest_length - bottom);
  return g;
}

}  // namespace

std::optional<SpringMassGait> SpringMassRunning(double speed, double step_length, double stiffness) {
  if (!(stiffness <= kStiffest)) return std::nullopt;
  const double period = step_length / speed;
  for (double rest_length = 1.0; rest_length >= 0.5 - 1e-9; rest_length -= 0.01) {
    // (y_m, u) -> (tau_s + t_f - D/V, 2 x_liftoff + xdot t_f - D), with a flight: ydot_liftoff > 0.
    const auto residual = [&](const Eigen::VectorXd& v) -> std::optional<Eigen::VectorXd> {
      const HalfStance h = IntegrateHalfStance(stiffness, rest_length, v[0], v[1]);
      if (!h.ok || h.liftoff[3] <= 0) return std::nullopt;
      const double flight = 2 * h.liftoff[3];
      return Eigen::Vector2d(2 * h.time + flight - period,
                             2 * h.liftoff[0] + h.liftoff[2] * flight - step_length);
    };
    for (const double compression : {2.0, 4.0, 1.0, 8.0}) {
      for (const double factor : {1.0, 0.8, 1.25}) {
        const Eigen::Vector2d guess(rest_length - std::min(compression / stiffness, 0.5 * rest_length),
                                    factor * speed);
        if (const std::optional<Eigen::VectorXd> x = Newton(residual, guess))
          return FromMidStance(stiffness, rest_length, (*x)[0], (*x)[1]);
      }
    }
  }
  return std::nullopt;
}

Eigen::VectorXd SpringMassDecision(const GaitProblem& problem, const SpringMassGait& gait) {
  using L = DecisionLayout;
  const int n = problem.intervals;
  Eigen::VectorXd z(L::size(n));
  z[L::kX0] = gait.touchdown.x;
  z[L::kY0] = gait.touchdown.y;
  z[L::kXdot0] = gait.touchdown.xdot;
  z[L::kYdot0] = gait.touchdown.ydot;
  z[L::stance_time(n)] = gait.stance_time;
  // l at knot i: by the stance's symmetry, l(tau_s/2 + s) = l(tau_s/2 - s), from mid-stance.
  const SpringRhs rhs{problem.tendon_stiffness, gait.rest_length};
  const double half = 0.5 * gait.stance_time;
  for (int i = 0; i <= n; ++i) {
    const double s = std::abs(gait.stance_time * problem.knot_fraction(i) - half);
    State y{0, gait.bottom_height, gait.bottom_speed, 0};
    if (s > 0) {
      auto stepper = odeint::make_controlled(kTolerance, kTolerance, odeint::runge_kutta_dopri5<State>());
      odeint::integrate_adaptive(stepper, rhs, y, 0.0, s, std::min(1e-3, s));
    }
    z[L::kForce0 + i] = std::max(0.0, problem.tendon_stiffness * (gait.rest_length - std::hypot(y[0], y[1])));
  }
  return z;
}

}  // namespace gaitopt
