#include "optimizer/stance.h"

#include <boost/math/tools/toms748_solve.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <cstdint>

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
    const double force = p.force_a * (1.0 - sigma) + p.force_b * sigma;
    const double l2 = x * x + yy * yy;
    const double l = std::sqrt(l2);
    const double il = 1.0 / l;
    const double il3 = il / l2;
    const double ex = x * il, ey = yy * il;  // unit vector from foot to mass

    // f(u, F): eq. (1).
    const double f[4] = {vx, vy, force * ex, -1.0 + force * ey};
    // A = df/du: only the acceleration rows depend on the position.
    const double axx = force * yy * yy * il3, axy = -force * x * yy * il3;
    const double ayx = axy, ayy = force * x * x * il3;

    // Leg power p = F l' and its smoothed positive part s = (p + sqrt(p^2 + delta^2) - delta) / 2.
    const double ldot = (x * vx + yy * vy) * il;
    const double power = force * ldot;
    const double r = std::sqrt(power * power + p.delta * p.delta);
    const double s = 0.5 * (power + r - p.delta);
    const double s_p = 0.5 * (1.0 + (r > 0 ? power / r : 0.0));
    const double s_delta = 0.5 * ((r > 0 ? p.delta / r : 1.0) - 1.0);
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
    // The explicit dependence on h: u' = h f and w' = h s(p, c h).
    double* dh = &dy[5 + 4 * 6];
    for (int i = 0; i < 4; ++i) dh[i] += f[i];
    dy[5 + 4 * kColumns + 6] += s + h * s_delta * p.delta_per_h;
  }
};

// Unsmoothed state and net work: (x, y, xdot, ydot, w) with w' = h F l'.
using ExactState = std::array<double, 5>;

struct ExactRhs {
  double force_a, force_b, h;

  void operator()(const ExactState& y, ExactState& dy, double sigma) const {
    const double force = force_a * (1.0 - sigma) + force_b * sigma;
    const double l = std::hypot(y[0], y[1]);
    dy[0] = h * y[2];
    dy[1] = h * y[3];
    dy[2] = h * force * y[0] / l;
    dy[3] = h * (-1.0 + force * y[1] / l);
    dy[4] = h * force * (y[0] * y[2] + y[1] * y[3]) / l;
  }

  double Power(const ExactState& y, double sigma) const {
    const double force = force_a * (1.0 - sigma) + force_b * sigma;
    return force * (y[0] * y[2] + y[1] * y[3]) / std::hypot(y[0], y[1]);
  }
};

// Step-size control: the state and the work at kTolerance, the sensitivities at a looser
// kSensitivityTolerance. Controlling all 40 components at 1e-12 costs three times as many steps
// for gradients far more accurate than SLSQP can use; the gradient test checks 1e-6 relative.
constexpr double kSensitivityTolerance = 1e-9;

struct StateErrorChecker {
  using value_type = double;
  using algebra_type = odeint::array_algebra;
  using operations_type = odeint::default_operations;

  template <class State, class Deriv, class Err, class Time>
  double error(algebra_type&, const State& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    double worst = 0;
    for (size_t i = 0; i < x_old.size(); ++i) {
      const double tol = i < 5 ? kTolerance : kSensitivityTolerance;
      const double scale = tol * (1.0 + std::abs(x_old[i]) + std::abs(dt) * std::abs(dxdt_old[i]));
      worst = std::max(worst, std::abs(x_err[i]) / scale);
    }
    return worst;
  }
};

template <class State, class Rhs>
void IntegrateTo(const Rhs& rhs, State& y, double from, double to) {
  auto stepper = odeint::make_controlled(kTolerance, kTolerance, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_adaptive(stepper, rhs, y, from, to, std::min(kFirstStep, to - from));
}

}  // namespace

void IntegrateWithSensitivities(const IntervalParams& params, SensitivityState& y) {
  for (int i = 4; i < kSensitivityState; ++i) y[i] = 0.0;
  for (int j = 0; j < 4; ++j) y[5 + 4 * j + j] = 1.0;
  using Stepper = odeint::runge_kutta_dopri5<SensitivityState>;
  odeint::controlled_runge_kutta<Stepper, StateErrorChecker> stepper{StateErrorChecker()};
  odeint::integrate_adaptive(stepper, SensitivityRhs{params}, y, 0.0, 1.0, kFirstStep);
}

ExactWork IntegrateExact(double force_a, double force_b, double h, std::array<double, 4>& u) {
  const ExactRhs rhs{force_a, force_b, h};
  ExactState y = {u[0], u[1], u[2], u[3], 0.0};
  ExactWork work;
  const auto add = [&work](double w, double sign) { (sign >= 0 ? work.positive : work.negative) += w; };

  auto stepper = odeint::make_controlled(kTolerance, kTolerance, odeint::runge_kutta_dopri5<ExactState>());
  double sigma = 0.0, dsigma = kFirstStep;
  double power = rhs.Power(y, sigma);
  while (sigma < 1.0) {
    dsigma = std::min(dsigma, 1.0 - sigma);
    const ExactState start = y;
    const double sigma_start = sigma;
    if (stepper.try_step(rhs, y, sigma, dsigma) != odeint::success) continue;
    const double power_end = rhs.Power(y, sigma);
    if (power * power_end < 0.0) {
      // The power changes sign inside the step: find its zero and split the work there. An error
      // d sigma in the root changes the split by O(p' d sigma^2), so 40 bits are plenty.
      const auto state_at = [&](double s) {
        ExactState ys = start;
        if (s > sigma_start) IntegrateTo(rhs, ys, sigma_start, s);
        return ys;
      };
      const auto power_at = [&](double s) { return rhs.Power(state_at(s), s); };
      std::uintmax_t iterations = 60;
      const auto bracket =
          boost::math::tools::toms748_solve(power_at, sigma_start, sigma, power, power_end,
                                            boost::math::tools::eps_tolerance<double>(40), iterations);
      const double root = 0.5 * (bracket.first + bracket.second);
      const double w_root = state_at(root)[4];
      add(w_root - start[4], power);
      add(y[4] - w_root, power_end);
    } else {
      add(y[4] - start[4], power + power_end);
    }
    power = power_end;
  }
  for (int i = 0; i < 4; ++i) u[i] = y[i];
  return work;
}

}  // namespace gaitopt::stance
