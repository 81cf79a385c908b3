// The collisional gaits on a slope (docs/collisional.md, "On a slope", S3-S18): inverted-pendulum
// walking, impulsive running and passive downhill walking, in the ground's frame (gravity
// (-sin G, -cos G)). Angles psi are measured from the true vertical: the stance leg at theta from
// the ground's normal is at psi = theta - G.
#include <algorithm>
#include <boost/math/quadrature/gauss_kronrod.hpp>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "analytic/minimize.h"
#include "analytic/slope_arc.h"
#include "model/cost.h"
#include "model/problem.h"

namespace gaitopt {
namespace slope_arc {

// int_0^beta dpsi / sqrt(c + 4 sin^2(psi/2)), c > 0: the time from the top of the arc to beta at
// top speed sqrt(c), half of the level ground's symmetric arc time (W3):
// 2 / sqrt(c + 4) [K(k) - F(pi/2 - beta/2, k)], k^2 = 4 / (c + 4).
double TimeFromTop(double c, double beta) {
  const double k = 2.0 / std::sqrt(c + 4.0);
  return 2.0 / std::sqrt(c + 4.0) * (std::comp_ellint_1(k) - std::ellint_1(k, 0.5 * M_PI - 0.5 * beta));
}

// int_alpha^beta dpsi / sqrt(c + 4 sin^2(psi/2)) for 0 <= alpha < beta < pi, with
// c + 4 sin^2(alpha/2) > 0 (S6): the time on the arc between two angles on one side of the top.
// For c > 0 by TimeFromTop; for c < 0 (the mass never reaches the top) with
// sin(psi/2) = (sqrt(-c)/2) cosh s, under which the integrand is the smooth 1/cos(psi/2).
double SegmentTime(double c, double alpha, double beta) {
  if (c > 0) return TimeFromTop(c, beta) - TimeFromTop(c, alpha);
  if (c == 0) return std::log(std::tan(0.25 * beta) / std::tan(0.25 * alpha));
  const double r = std::sqrt(-c);
  const auto s_of = [r](double psi) { return std::acosh(std::max(2.0 * std::sin(0.5 * psi) / r, 1.0)); };
  const auto integrand = [r](double s) {
    const double half = 0.5 * r * std::cosh(s);  // sin(psi/2)
    return 1.0 / std::sqrt(std::max(1.0 - half * half, 1e-300));
  };
  return boost::math::quadrature::gauss_kronrod<double, 61>::integrate(integrand, s_of(alpha), s_of(beta), 15,
                                                                       1e-14);
}

void CheckSlope(double speed, double step_length, double slope, const char* what) {
  if (!(speed > 0) || !std::isfinite(speed) || !(step_length > 0 && step_length < 2) ||
      !std::isfinite(slope) || !(std::abs(slope) < 0.5)) {
    throw std::invalid_argument(std::string(what) + " needs V > 0, 0 < D < 2 and |G| < 0.5");
  }
}

}  // namespace slope_arc

namespace {

using slope_arc::CheckSlope;
using slope_arc::SegmentTime;
using slope_arc::TimeFromTop;

// Bounds of the search in log m, m the least speed squared on the arc (as the level ground's).
constexpr double kLowestLogLeastSpeed2 = -30.0;

// The unit rigid leg's arc from theta = -phi to +phi under tilted gravity (S3-S6) at least speed
// squared m on it: at the top (psi = 0) where the arc passes it, else at the end nearer to it.
struct SlopeArc {
  double time = 0;
  double heelstrike_speed2 = 0;  // v0^2 at psi0 = -phi - G
  double pushoff_speed2 = 0;     // v1^2 at psi1 = phi - G
  bool passes_top = false;
};

SlopeArc ArcOnSlope(double m, double phi, double slope) {
  const double psi0 = -phi - slope, psi1 = phi - slope;
  SlopeArc arc;
  double c = m;  // v^2 = c + 4 sin^2(psi/2) on the arc (S3)
  arc.passes_top = psi0 <= 0 && psi1 >= 0;
  if (arc.passes_top) {
    arc.time = TimeFromTop(c, -psi0) + TimeFromTop(c, psi1);
  } else {
    const double near = std::min(std::abs(psi0), std::abs(psi1)),
                 far = std::max(std::abs(psi0), std::abs(psi1));
    const double s = std::sin(0.5 * near);
    c = m - 4.0 * s * s;
    arc.time = SegmentTime(c, near, far);
  }
  const double s0 = std::sin(0.5 * psi0), s1 = std::sin(0.5 * psi1);
  arc.heelstrike_speed2 = c + 4.0 * s0 * s0;
  arc.pushoff_speed2 = c + 4.0 * s1 * s1;
  return arc;
}

// The transfer (S8): push-off P and heel strike H of the walk that leaves the arc at speed v1 and
// lands on the next at v0; sin 2phi = D sqrt(1 - D^2/4), cos 2phi = 1 - D^2/2.
void Transfer(double step_length, double v0, double v1, double& pushoff, double& heelstrike) {
  const double sin2 = step_length * std::sqrt(1.0 - 0.25 * step_length * step_length);
  const double cos2 = 1.0 - 0.5 * step_length * step_length;
  pushoff = (v0 - v1 * cos2) / sin2;
  heelstrike = (v1 - v0 * cos2) / sin2;
}

}  // namespace

SlopeWalk InvertedPendulumWalkOnSlope(double speed, double step_length, double slope) {
  CheckSlope(speed, step_length, slope, "walking on a slope");
  SlopeWalk walk;
  walk.half_angle = std::asin(0.5 * step_length);
  const double period = step_length / speed;
  // The arc time falls as its least speed grows (S7): T(m) = D/V in log m. Where the arc passes
  // its top T grows without bound as m -> 0; where it does not, T(0) is the slowest walk.
  const auto residual = [&](double log_m) {
    return ArcOnSlope(std::exp(log_m), walk.half_angle, slope).time - period;
  };
  if (residual(kLowestLogLeastSpeed2) < 0) {
    throw std::invalid_argument("walking on a slope: V below the arc's slowest traverse at this slope");
  }
  double hi = 0.0;
  while (residual(hi) > 0) hi += 2.0;
  std::uintmax_t iterations = 200;
  const auto root = boost::math::tools::toms748_solve(
      residual, kLowestLogLeastSpeed2, hi, boost::math::tools::eps_tolerance<double>(52), iterations);
  const SlopeArc arc = ArcOnSlope(std::exp(0.5 * (root.first + root.second)), walk.half_angle, slope);
  walk.arc_passes_top = arc.passes_top;
  walk.heelstrike_speed = std::sqrt(arc.heelstrike_speed2);
  walk.pushoff_speed = std::sqrt(arc.pushoff_speed2);
  Transfer(step_length, walk.heelstrike_speed, walk.pushoff_speed, walk.pushoff_impulse,
           walk.heelstrike_impulse);
  // S9: each impulse along its leg does its kinetic energy's change.
  walk.positive_work = 0.5 * walk.pushoff_impulse * walk.pushoff_impulse;
  walk.negative_work = -0.5 * walk.heelstrike_impulse * walk.heelstrike_impulse;
  walk.cost = walk.positive_work / step_length;
  // S5: F = cos psi - v^2 is least at the arc's ends.
  const double phi = walk.half_angle;
  walk.least_leg_force =
      std::min(std::cos(phi + slope) - arc.heelstrike_speed2, std::cos(phi - slope) - arc.pushoff_speed2);
  walk.feasible = walk.pushoff_impulse >= 0 && walk.heelstrike_impulse >= 0 && walk.least_leg_force >= 0;
  return walk;
}

SlopeRun ImpulsiveRunOnSlope(double speed, double step_length, double slope) {
  CheckSlope(speed, step_length, slope, "impulsive running on a slope");
  // S12-S14: one flight of the whole period T = D/V between bounces; the bounce, an impulse T
  // along the true vertical n = -g, turns the velocity's component along n from w_- to w_+
  // (S13), and the leg power has the sign of that component: negative work while it is below 0.
  const double period = step_length / speed;
  const double w_in = speed * std::sin(slope) - 0.5 * period, w_out = speed * std::sin(slope) + 0.5 * period;
  SlopeRun run;
  const auto positive = [](double w) { return w > 0 ? w : 0.0; };
  run.positive_work = 0.5 * (positive(w_out) * positive(w_out) - positive(w_in) * positive(w_in));
  run.negative_work = -0.5 * (positive(-w_in) * positive(-w_in) - positive(-w_out) * positive(-w_out));
  run.cost = run.positive_work / step_length;
  return run;
}

PassiveWalk PassiveWalking(double step_length, double slope) {
  CheckSlope(1.0, step_length, slope, "passive walking");
  PassiveWalk passive;
  if (slope >= 0) return passive;
  const double phi = std::asin(0.5 * step_length);
  // S17: P = 0, v0 = v1 cos 2phi, and the heel strike's loss is gravity's work D |sin G|.
  const double sin2 = step_length * std::sqrt(1.0 - 0.25 * step_length * step_length);
  const double cos2 = 1.0 - 0.5 * step_length * step_length;
  const double v1_2 = -2.0 * step_length * std::sin(slope) / (sin2 * sin2);
  const double v0_2 = v1_2 * cos2 * cos2;
  passive.heelstrike_speed = std::sqrt(v0_2);
  passive.pushoff_speed = std::sqrt(v1_2);
  // S18: (i) the arc, if it passes its top, does so at a positive speed; (ii) compressive ends.
  const double psi0 = -phi - slope, s0 = std::sin(0.5 * psi0);
  const bool passes_top = psi0 <= 0;
  const double top2 = v0_2 - 4.0 * s0 * s0;
  const bool over_the_top = !passes_top || top2 > 0;
  const bool compressive = std::cos(phi + slope) - v0_2 >= 0 && std::cos(phi - slope) - v1_2 >= 0;
  passive.exists = over_the_top && compressive && cos2 > 0;
  if (!over_the_top) return passive;
  passive.speed = step_length / ArcOnSlope(passes_top ? top2 : v0_2, phi, slope).time;
  return passive;
}

SlopeCollisionalGaits CollisionalOnSlope(double speed, double step_length, double slope) {
  SlopeCollisionalGaits gaits;
  try {
    gaits.walking = InvertedPendulumWalkOnSlope(speed, step_length, slope);
  } catch (const std::invalid_argument&) {
  }
  gaits.impulsive_running = ImpulsiveRunOnSlope(speed, step_length, slope);
  gaits.pendular_running = OptimalPendularRunOnSlope(speed, step_length, slope);
  gaits.passive_walking = PassiveWalking(step_length, slope);
  // The cheapest feasible of the three (the bounce is always feasible), as the reference's
  // candidates: the family's ends are the bounce and the walk.
  gaits.optimal = GaitLabel::kImpulsiveRunning;
  gaits.optimal_cost = gaits.impulsive_running.cost;
  if (gaits.walking && gaits.walking->feasible && gaits.walking->cost < gaits.optimal_cost) {
    gaits.optimal = GaitLabel::kWalking;
    gaits.optimal_cost = gaits.walking->cost;
  }
  if (gaits.pendular_running && gaits.pendular_running->cost < gaits.optimal_cost) {
    gaits.optimal = GaitLabel::kPendularRunning;
    gaits.optimal_cost = gaits.pendular_running->cost;
  }
  return gaits;
}

std::optional<double> PassiveSlope(double speed, double step_length) {
  CheckSlope(speed, step_length, 0.0, "the passive slope");
  // P(G) of the unit-leg walk at (V, D): positive on level ground where walking needs push-off,
  // falling as the slope steepens downhill. Scanned from G = 0 down for the first sign change
  // (the walk does not exist where no arc is that slow), then bracketed to full precision.
  const auto pushoff = [&](double slope) -> std::optional<double> {
    try {
      return InvertedPendulumWalkOnSlope(speed, step_length, slope).pushoff_impulse;
    } catch (const std::invalid_argument&) {
      return std::nullopt;
    }
  };
  constexpr int kScan = 100;
  constexpr double kSteepest = -0.4999;
  std::optional<double> upper = pushoff(0.0);
  double g_upper = 0.0;
  for (int i = 1; i <= kScan; ++i) {
    const double g = kSteepest * i / kScan;
    const std::optional<double> p = pushoff(g);
    if (upper && p && *upper > 0 && *p <= 0) {
      // Inside the bracket a slope with no walk that slow counts as past the root (P < 0).
      std::uintmax_t iterations = 200;
      const auto root = boost::math::tools::toms748_solve(
          [&](double s) { return pushoff(s).value_or(-1.0); }, g, g_upper, *p, *upper,
          boost::math::tools::eps_tolerance<double>(50), iterations);
      return 0.5 * (root.first + root.second);
    }
    upper = p;
    g_upper = g;
  }
  return std::nullopt;
}

WeightedSlopeMinimum LeastWeightedCostOverSlopes(double speed, double step_length,
                                                 double positive_work_weight, double negative_work_weight,
                                                 double slope_lo, double slope_hi) {
  if (!(slope_lo <= slope_hi))
    throw std::invalid_argument("the least weighted cost: needs slope_lo <= slope_hi");
  CheckSlope(speed, step_length, slope_lo, "the least weighted cost over slopes");
  CheckSlope(speed, step_length, slope_hi, "the least weighted cost over slopes");
  const auto at = [&](double slope) {
    const SlopeCollisionalGaits g = CollisionalOnSlope(speed, step_length, slope);
    WeightedSlopeMinimum m;
    m.slope = slope;
    m.cost = g.optimal_cost;
    m.gait = g.optimal;
    // S2c: C_w = (B1 + B2) C - B2 sin G on every periodic gait.
    m.cost_weighted = WeightedCostFromNetWork(positive_work_weight, negative_work_weight, g.optimal_cost,
                                              std::sin(slope), 1.0);
    return m;
  };
  // C_w* is piecewise smooth in G (a kink where the optimal family changes); the grid finds the
  // right piece, Brent's method its minimum (the reference, S21, a ternary search).
  const int intervals = std::max(1, static_cast<int>(std::ceil((slope_hi - slope_lo) / 0.01)));
  const double slope = MinimizeOnGrid([&](double g) { return at(g).cost_weighted; }, slope_lo, slope_hi,
                                      intervals, std::numeric_limits<double>::digits / 2)
                           .first;
  return at(slope);
}

}  // namespace gaitopt