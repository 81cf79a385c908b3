// The stance dynamics of eq. (1) and the smoothed positive part of the leg power, each written once
// for every integrator that needs them (the stance integrator with its sensitivities, the exact
// integration, the interval Hessian). Thread safety: pure functions.
#ifndef GAITOPT_MODEL_DYNAMICS_H_
#define GAITOPT_MODEL_DYNAMICS_H_

#include <array>
#include <cmath>

namespace gaitopt {

// The leg force on one grid interval, linear in its normalised time sigma in [0, 1]:
// F(sigma) = F_a (1 - sigma) + F_b sigma [body weights] (Methods: piecewise-linear force).
inline double IntervalForce(double force_a, double force_b, double sigma) {
  return force_a * (1.0 - sigma) + force_b * sigma;
}

// The leg's geometry at a mass state (x, y, xdot, ydot) relative to the foot: its length l, 1 / l,
// the unit vector e = (x, y) / l from foot to mass, and the leg speed l' = e . v.
struct LegGeometry {
  double length_squared = 0, length = 0, inverse_length = 0, ex = 0, ey = 0, speed = 0;
};
inline LegGeometry Leg(double x, double y, double xdot, double ydot) {
  LegGeometry g;
  g.length_squared = x * x + y * y;
  g.length = std::sqrt(g.length_squared);
  g.inverse_length = 1.0 / g.length;
  g.ex = x * g.inverse_length;
  g.ey = y * g.inverse_length;
  g.speed = (x * xdot + y * ydot) * g.inverse_length;
  return g;
}

// The right-hand side f(u, F) of eq. (1) in the ground's frame: u' = (xdot, ydot, g_x + F e_x,
// g_y + F e_y), gravity (g_x, g_y) = (-sin G, -cos G) [g], the leg force F along e [body weights].
inline std::array<double, 4> StanceRhs(const LegGeometry& leg, double xdot, double ydot, double force,
                                       double gravity_x, double gravity_y) {
  return {xdot, ydot, gravity_x + force * leg.ex, gravity_y + force * leg.ey};
}

// The smoothed positive part of the leg power p = F l' (docs/transcription.md, T4),
// s(p, delta) = (p + sqrt(p^2 + delta^2) - delta) / 2, with its derivatives (H5). At p = delta = 0
// (r = 0) the first derivatives take their limits along p and the second are 0.
struct SmoothedPower {
  double value = 0;                                                // s
  double d_power = 0;                                              // s_p = (1 + p / r) / 2
  double d_delta = 0;                                              // s_delta = (delta / r - 1) / 2
  double d_power_power = 0, d_power_delta = 0, d_delta_delta = 0;  // delta^2, -p delta, p^2 over 2 r^3
};
inline SmoothedPower SmoothPositivePart(double power, double delta) {
  const double r = std::sqrt(power * power + delta * delta);
  const double ir = r > 0 ? 1.0 / r : 0.0;
  const double ir3 = ir * ir * ir;
  SmoothedPower s;
  s.value = 0.5 * (power + r - delta);
  s.d_power = 0.5 * (1.0 + (r > 0 ? power / r : 0.0));
  s.d_delta = 0.5 * ((r > 0 ? delta / r : 1.0) - 1.0);
  s.d_power_power = 0.5 * delta * delta * ir3;
  s.d_power_delta = -0.5 * power * delta * ir3;
  s.d_delta_delta = 0.5 * power * power * ir3;
  return s;
}

}  // namespace gaitopt

#endif  // GAITOPT_MODEL_DYNAMICS_H_
