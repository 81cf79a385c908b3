// Analytic costs of the collisional gaits (docs/collisional.md).
#include "analytic/collisional.h"

#include <algorithm>
#include <boost/math/tools/toms748_solve.hpp>
#include <cmath>
#include <cstdint>
#include <functional>
#include <limits>
#include <stdexcept>

#include "analytic/minimize.h"
#include "model/problem.h"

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

constexpr double kLowestLogTopSpeed2 = -30.0;

// Searched speed range of the boundaries, and the resolution of their bisection.
constexpr double kBoundarySpeedMin = 0.05;
constexpr double kBoundarySpeedMax = 3.0;
constexpr int kBoundaryScan = 60;
constexpr double kBoundaryTolerance = 1e-7;

// Samples of phi before the local refinement of the pendular optimum.
constexpr int kAngleSamples = 48;

// Root of a residual (period error) that decreases in the log of the arc's top speed squared.
// Below top speed^2 = e^-30 the modulus k rounds towards 1; that bounds V from below by about D/30.
double SolveLogTopSpeed2(const std::function<double(double)>& residual, const char* what) {
  double lo = kLowestLogTopSpeed2, hi = 0.0;
  if (residual(lo) < 0) throw std::invalid_argument(std::string(what) + ": speed below the arc-time range");
  while (residual(hi) > 0) hi += 2.0;
  std::uintmax_t iterations = 200;
  const auto root = boost::math::tools::toms748_solve(
      residual, lo, hi, boost::math::tools::eps_tolerance<double>(52), iterations);
  return 0.5 * (root.first + root.second);
}

void CheckSpeedAndStep(double speed, double step_length, const char* what) {
  if (!(speed > 0) || !std::isfinite(speed) || !(step_length > 0 && step_length < 2)) {
    throw std::invalid_argument(std::string(what) + " needs V > 0 and 0 < D < 2");
  }
}

}  // namespace

CollisionalWalk InvertedPendulumWalk(double speed, double step_length) {
  CheckSpeedAndStep(speed, step_length, "inverted-pendulum walk");
  CollisionalWalk walk;
  walk.half_angle = std::asin(0.5 * step_length);
  const double period = step_length / speed;
  // T decreases monotonically in the top speed; solve T = D/V in log(top speed^2).
  const auto residual = [&](double log_top2) {
    return ArcTime(std::exp(log_top2), walk.half_angle) - period;
  };
  const double top2 = std::exp(SolveLogTopSpeed2(residual, "inverted-pendulum walk"));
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

PendularRun PendularRunAt(double speed, double step_length, double angle) {
  CheckSpeedAndStep(speed, step_length, "pendular run");
  const double phi_max = std::asin(0.5 * step_length);
  if (!(angle >= 0 && angle <= phi_max))
    throw std::invalid_argument("pendular run: angle outside [0, asin(D/2)]");
  PendularRun r;
  r.angle = angle;
  const double s = std::sin(angle), c = std::cos(angle);
  const double gap = std::max(step_length - 2.0 * s, 0.0);  // flight distance D - 2 sin(phi)
  const double period = step_length / speed;
  // P2: u = v_x cos(phi) - v_y sin(phi) with v_y = t_f / 2 = gap / (2 v_x) gives
  // cos(phi) v_x^2 - u v_x - gap sin(phi) / 2 = 0.
  const auto flight_speed = [&](double u) { return (u + std::sqrt(u * u + 2.0 * gap * s * c)) / (2.0 * c); };
  const auto arc_speed = [&](double log_top2) { return std::sqrt(std::exp(log_top2) + 2.0 * (1.0 - c)); };
  // P3: arc time + flight time = D/V, decreasing in the top speed of the arc.
  const auto residual = [&](double log_top2) {
    const double vx = flight_speed(arc_speed(log_top2));
    return ArcTime(std::exp(log_top2), angle) + gap / vx - period;
  };
  const double log_top2 = SolveLogTopSpeed2(residual, "pendular run");
  r.arc_speed = arc_speed(log_top2);
  r.takeoff_xdot = flight_speed(r.arc_speed);
  r.flight_time = gap / r.takeoff_xdot;
  r.takeoff_ydot = 0.5 * r.flight_time;
  r.arc_time = ArcTime(std::exp(log_top2), angle);
  r.flight_fraction = r.flight_time / period;
  // P4: the push-off adds the radial component J; the heel strike removes it again.
  r.pushoff_impulse = r.takeoff_xdot * s + r.takeoff_ydot * c;
  r.cost = 0.5 * r.pushoff_impulse * r.pushoff_impulse / step_length;
  r.feasible = angle == 0.0 || r.arc_speed * r.arc_speed <= c;
  return r;
}

PendularRun OptimalPendularRun(double speed, double step_length) {
  CheckSpeedAndStep(speed, step_length, "pendular run");
  const double phi_max = std::asin(0.5 * step_length);
  const auto cost = [&](double phi) {
    const PendularRun r = PendularRunAt(speed, step_length, std::clamp(phi, 0.0, phi_max));
    return r.feasible ? r.cost : std::numeric_limits<double>::infinity();
  };
  // Sample, then refine the best sample between its neighbours with Brent's method.
  double phi = MinimizeOnGrid(cost, 0.0, phi_max, kAngleSamples, 50).first;
  // Ends within the refinement's resolution are the ends: walking or impulsive running exactly.
  if (phi < 1e-9 * phi_max) phi = 0.0;
  if (phi > phi_max * (1.0 - 1e-9)) phi = phi_max;
  return PendularRunAt(speed, step_length, phi);
}

FlatWalk FlatWalking(double speed, double step_length) {
  CheckSpeedAndStep(speed, step_length, "flat walk");
  FlatWalk f;
  f.height = std::sqrt(1.0 - 0.25 * step_length * step_length);
  f.cost = step_length / (8.0 * f.height);
  return f;
}

namespace {

// Relative angular margin within which the pendular optimum counts as one of its limits.
constexpr double kLimitAngle = 1e-6;

GaitLabel OptimalLabel(const PendularRun& best, double step_length) {
  const double phi_max = std::asin(0.5 * step_length);
  if (best.angle <= kLimitAngle * phi_max) return GaitLabel::kImpulsiveRunning;
  if (best.angle >= phi_max * (1.0 - kLimitAngle)) return GaitLabel::kWalking;
  return GaitLabel::kPendularRunning;
}

// Bisection of a predicate that is true below a speed and false above it.
double BisectSpeed(double lo, double hi, const std::function<bool(double)>& below) {
  while (hi - lo > kBoundaryTolerance * hi) {
    const double mid = 0.5 * (lo + hi);
    (below(mid) ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

// The boundaries of one step length from the optimal label and the leg's pull as functions of V:
// a scan for the first change of label, then bisection; the arc-time solver supports V > D/30.
GaitBoundaries ScanBoundaries(double step_length, const std::function<GaitLabel(double)>& label,
                              const std::function<bool(double)>& pulls) {
  GaitBoundaries b;
  const double slowest = std::max(kBoundarySpeedMin, step_length / 25.0);
  double previous_v = slowest;
  GaitLabel previous = label(previous_v);
  for (int i = 1; i <= kBoundaryScan; ++i) {
    const double v = slowest + (kBoundarySpeedMax - slowest) * i / kBoundaryScan;
    const GaitLabel now = label(v);
    if (previous == GaitLabel::kWalking && now != GaitLabel::kWalking && !b.walk_to_pendular) {
      b.walk_to_pendular =
          BisectSpeed(previous_v, v, [&](double x) { return label(x) == GaitLabel::kWalking; });
    }
    if (now == GaitLabel::kImpulsiveRunning && previous != GaitLabel::kImpulsiveRunning &&
        !b.pendular_to_impulsive) {
      b.pendular_to_impulsive =
          BisectSpeed(previous_v, v, [&](double x) { return label(x) != GaitLabel::kImpulsiveRunning; });
    }
    previous_v = v;
    previous = now;
  }
  if (!pulls(slowest) && pulls(kBoundarySpeedMax)) {
    b.walk_feasibility = BisectSpeed(slowest, kBoundarySpeedMax, [&](double v) { return !pulls(v); });
  }
  return b;
}

}  // namespace

CollisionalGaits Collisional(double speed, double step_length) {
  CollisionalGaits g;
  g.walking = InvertedPendulumWalk(speed, step_length);
  g.impulsive_running = ImpulsiveRunCost(speed, step_length);
  g.pendular_running = OptimalPendularRun(speed, step_length);
  g.flat_walking = FlatWalking(speed, step_length);
  g.optimal = OptimalLabel(g.pendular_running, step_length);
  g.optimal_cost = g.pendular_running.cost;
  return g;
}

CollisionalGaits AnalyticOptimum(double speed, double step_length, double slope) {
  if (slope == 0) return Collisional(speed, step_length);
  const SlopeCollisionalGaits s = CollisionalOnSlope(speed, step_length, slope);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CollisionalGaits g;
  g.walking.cost = s.walking ? s.walking->cost : nan;
  g.walking.feasible = s.walking && s.walking->feasible;
  g.walking.pushoff_speed = s.walking ? s.walking->pushoff_speed : nan;
  g.walking.half_angle = std::asin(0.5 * step_length);
  g.impulsive_running = s.impulsive_running.cost;
  g.pendular_running.cost = s.pendular_running ? s.pendular_running->cost : nan;
  g.pendular_running.angle =
      s.pendular_running ? 0.5 * (s.pendular_running->heelstrike_angle + s.pendular_running->pushoff_angle)
                         : nan;
  g.pendular_running.feasible = s.pendular_running.has_value();
  g.flat_walking.cost = nan;
  g.flat_walking.feasible = false;
  g.optimal = s.optimal;
  g.optimal_cost = s.optimal_cost;
  g.optimum_at_lower_bound =
      s.optimal_cost - std::max(0.0, std::sin(slope)) <= 1e-9 * CostErrorScale(s.optimal_cost, slope);
  g.optimum_is_upper_bound = s.pendular_running && !s.pendular_running->complete;
  return g;
}

WalkAndRun AnalyticWalkAndRun(double speed, double step_length, double slope) {
  WalkAndRun g;
  try {
    if (slope == 0) {
      g.walking = InvertedPendulumWalk(speed, step_length);
    } else {
      const SlopeWalk walk = InvertedPendulumWalkOnSlope(speed, step_length, slope);
      CollisionalWalk w;
      w.cost = walk.cost;
      w.pushoff_speed = walk.pushoff_speed;
      w.half_angle = walk.half_angle;
      w.feasible = walk.feasible;
      g.walking = w;
    }
  } catch (const std::invalid_argument&) {
  }
  g.impulsive_running =
      slope == 0 ? ImpulsiveRunCost(speed, step_length) : ImpulsiveRunOnSlope(speed, step_length, slope).cost;
  return g;
}

GaitBoundaries AnalyticBoundaries(double step_length) {
  CheckSpeedAndStep(1.0, step_length, "gait boundaries");
  // Compression-only walking: V_I(V)^2 - cos(phi) increases with V.
  const double cos_phi = std::cos(std::asin(0.5 * step_length));
  return ScanBoundaries(
      step_length, [&](double v) { return OptimalLabel(OptimalPendularRun(v, step_length), step_length); },
      [&](double v) {
        const CollisionalWalk w = InvertedPendulumWalk(v, step_length);
        return w.pushoff_speed * w.pushoff_speed > cos_phi;
      });
}

GaitBoundaries AnalyticBoundaries(double step_length, double slope) {
  if (slope == 0) return AnalyticBoundaries(step_length);
  CheckSpeedAndStep(1.0, step_length, "gait boundaries");
  // On a slope (docs/collisional.md, S10): the walk's leg pulls where F = cos psi - v^2 < 0 at an
  // end of the arc, which also grows with V.
  return ScanBoundaries(
      step_length, [&](double v) { return CollisionalOnSlope(v, step_length, slope).optimal; },
      [&](double v) {
        try {
          return InvertedPendulumWalkOnSlope(v, step_length, slope).least_leg_force < 0;
        } catch (const std::invalid_argument&) {
          return false;
        }
      });
}

}  // namespace gaitopt
