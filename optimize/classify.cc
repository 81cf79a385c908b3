// Gait classification from measured features of a solution (docs/transcription.md, "Classification").
#include <algorithm>
#include <cmath>

#include "analytic/collisional.h"
#include "optimize/optimize.h"

namespace gaitopt {
namespace {

// Flight shorter than this fraction of the period counts as none (walking).
constexpr double kNoFlight = 1e-3;
// A stance at most this many times epsilon, or this fraction of the period, is an impulse.
constexpr double kImpulsiveStanceFactor = 2.0;
constexpr double kImpulsiveStanceFraction = 0.02;
// A knot is on a pendulum arc when the leg hardly changes length. The arc's length is not 1 at
// finite N: the heel-strike interval compresses the leg a little first (L = 0.978 at N = 8).
constexpr double kPendularLegSpeed = 0.02;
// Pendular running needs at least this fraction of its stance on the arc.
constexpr double kPendularFraction = 0.25;
// A force pulse is a run of knots above this fraction of the peak force.
constexpr double kPulseLevel = 0.05;
// A leg in contact is unloaded below this force [m g].
constexpr double kUnloaded = 0.05;
// With a series tendon, a gait whose muscle does less than this fraction of the leg's positive work
// is the spring's: a spring-mass gait (docs/tendon.md, "Labels").
constexpr double kSpringMassShare = 0.5;

}  // namespace

GaitFeatures ClassifyGait(const GaitProblem& problem, const GaitTrajectory& g) {
  GaitFeatures f;
  const double period = problem.step_time();
  f.flight_fraction = g.flight_time / period;
  f.stance_fraction = g.stance_time / period;
  const int intervals = static_cast<int>(g.leg_force.size()) - 1;
  const auto on_arc = [&](int i) { return std::abs(g.leg_speed[i]) < kPendularLegSpeed; };
  double arc_time = 0;
  for (int k = 0; k < intervals; ++k) {
    if (on_arc(k) && on_arc(k + 1)) arc_time += g.time[k + 1] - g.time[k];
  }
  f.pendular_fraction = g.stance_time > 0 ? arc_time / g.stance_time : 0.0;
  f.peak_force = *std::max_element(g.leg_force.begin(), g.leg_force.end());
  const auto high = [&](int i) { return g.leg_force[i] > kPulseLevel * f.peak_force; };
  double pulse_time = 0;     // of the intervals that touch a knot of a pulse
  double between_force = 0;  // the largest force at a knot outside the pulses
  for (int i = 0; i <= intervals; ++i) {
    f.force_pulses += high(i) && (i == 0 || !high(i - 1));
    if (i < intervals && (high(i) || high(i + 1))) pulse_time += g.time[i + 1] - g.time[i];
    if (!high(i)) between_force = std::max(between_force, g.leg_force[i]);
  }
  // One pulse as short as an impulsive stance, the leg unloaded for the rest of the stance however
  // long: the mass flies, the foot merely touching (at (1.01, 0.1) the optimum's
  // "stance" is the whole period, its force below 0.005 m g outside one knot, and C is D / (8 V^2)
  // to 1e-8). That is impulsive running; a walk's arc carries about the weight.
  const bool unloaded_contact = f.force_pulses == 1 && between_force < kUnloaded &&
                                (pulse_time <= kImpulsiveStanceFactor * problem.min_stance ||
                                 pulse_time <= kImpulsiveStanceFraction * period);

  if (!problem.rigid_tendon() && g.muscle_positive_work < kSpringMassShare * g.positive_work) {
    f.label = f.flight_fraction < kNoFlight ? GaitLabel::kGroundedRunning : GaitLabel::kSpringMassRunning;
  } else if (unloaded_contact) {
    f.label = GaitLabel::kImpulsiveRunning;
  } else if (f.flight_fraction < kNoFlight) {
    f.label = GaitLabel::kWalking;
  } else if (g.stance_time <= kImpulsiveStanceFactor * problem.min_stance ||
             f.stance_fraction <= kImpulsiveStanceFraction) {
    f.label = GaitLabel::kImpulsiveRunning;
  } else if (f.pendular_fraction >= kPendularFraction) {
    f.label = GaitLabel::kPendularRunning;
  } else {
    f.label = GaitLabel::kOther;
  }
  return f;
}

}  // namespace gaitopt
