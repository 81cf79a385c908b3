// Start points (Methods: "a variety of initial guesses"): walking-, running- and pendular-like
// guesses, seeded random ones, and resampling a solved gait onto another grid.
#include <Eigen/Dense>
#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <string>

#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {

namespace {

using L = DecisionLayout;

// Uniform double in [lo, hi) from the top 53 bits, so the starts do not depend on how a standard
// library implements its distributions.
double Uniform(std::mt19937_64& rng, double lo, double hi) {
  return lo + (hi - lo) * static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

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
  // A rigid leg's arc over the whole period, from -phi to +phi with 2 sin(phi) = D, entered fast
  // enough to pass the top at about V: v^2 = V^2 + 2 (1 - cos phi) by the pendulum's energy. It
  // knows nothing of the collisional walk's speeds, which judge the answer and never steer it.
  const double phi = std::asin(0.5 * p.step_length);
  const double speed = std::sqrt(p.speed * p.speed + 2.0 * (1.0 - std::cos(phi)));
  return ArcStart(p, phi, speed, p.step_time());
}

StartPoint PendularStart(const GaitProblem& p) {
  // Half a walk's arc, from -phi with phi = asin(D/2) / 2, entered as the walking start is, fast
  // enough to pass the top at about V, for about 2 phi / V (at most half the period), then a flight
  // over the rest: a guess between the walk and the bounce that knows nothing of the collisional
  // pendular run's angle.
  const double phi = 0.5 * std::asin(0.5 * p.step_length);
  const double speed = std::sqrt(p.speed * p.speed + 2.0 * (1.0 - std::cos(phi)));
  return ArcStart(p, phi, speed, std::min(2.0 * phi / p.speed, 0.5 * p.step_time()));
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
  StartPoint out{ResampleDecision(start.z, p), {}, start.single_shot_misses, start.step_length};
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

}  // namespace gaitopt
