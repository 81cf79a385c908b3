// Analytic costs of the collisional gaits (docs/collisional.md).
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "optimizer/optimizer.h"

namespace gaitopt {
namespace {

// Time to swing a unit inverted pendulum from -phi to +phi when its speed at the top is
// sqrt(top_speed2): with a = v^2 + 2 cos(theta) conserved, a = top_speed2 + 2, and
//   T = 4 / sqrt(a + 2) [K(k) - F(pi/2 - phi/2, k)],  k^2 = 4 / (a + 2)   (docs/collisional.md, W3).
double ArcTime(double top_speed2, double phi) {
  const double a_plus_2 = top_speed2 + 4.0;
  const double k = std::sqrt(4.0 / a_plus_2);
  const double half_pi = 0.5 * M_PI;
  return 4.0 / std::sqrt(a_plus_2) * (std::comp_ellint_1(k) - std::ellint_1(k, half_pi - 0.5 * phi));
}

}  // namespace

CollisionalWalk InvertedPendulumWalk(double speed, double step_length) {
  if (!(speed > 0) || !(step_length > 0 && step_length < 2)) {
    throw std::invalid_argument("inverted-pendulum walk needs V > 0 and 0 < D < 2");
  }
  CollisionalWalk walk;
  walk.half_angle = std::asin(0.5 * step_length);
  const double period = step_length / speed;
  // T decreases monotonically in the top speed; solve T = D/V in log(top speed^2).
  const auto residual = [&](double log_top2) {
    return ArcTime(std::exp(log_top2), walk.half_angle) - period;
  };
  // Below top speed^2 = e^-30 the modulus k rounds towards 1; that bounds V from below by about D/30.
  double lo = -30.0, hi = 0.0;
  if (residual(lo) < 0) throw std::invalid_argument("inverted-pendulum walk: speed below the arc-time range");
  while (residual(hi) > 0) hi += 2.0;
  std::uintmax_t iterations = 200;
  const auto root = boost::math::tools::toms748_solve(
      residual, lo, hi, boost::math::tools::eps_tolerance<double>(52), iterations);
  const double top2 = std::exp(0.5 * (root.first + root.second));
  // Energy: V_I^2 + 2 cos(phi) = top^2 + 2.
  const double cos_phi = std::cos(walk.half_angle);
  walk.pushoff_speed = std::sqrt(top2 + 2.0 * (1.0 - cos_phi));
  walk.cost = step_length * walk.pushoff_speed * walk.pushoff_speed / (8.0 - 2.0 * step_length * step_length);
  walk.feasible = walk.pushoff_speed * walk.pushoff_speed <= cos_phi;
  return walk;
}

double ImpulsiveRunCost(double speed, double step_length) {
  return step_length / (8.0 * speed * speed);
}

}  // namespace gaitopt
