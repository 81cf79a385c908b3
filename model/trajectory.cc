// The exact evaluation of a gait: the stance integrated with its work split at every zero of the
// leg power, and the ballistic flight (eq. 2).
#include "model/trajectory.h"

#include <array>
#include <cmath>
#include <stdexcept>
#include <string>

#include "model/cost.h"
#include "model/flight.h"
#include "model/stance.h"

namespace gaitopt {

using L = DecisionLayout;

GaitTrajectory EvaluateGait(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                            const std::vector<MassState>& segment_starts) {
  ValidateProblem(problem);
  const int intervals = problem.intervals;
  if (z.size() != L::size(intervals)) throw std::invalid_argument("decision vector size does not match N");
  const int segments = static_cast<int>(segment_starts.size()) + 1;
  if (intervals % segments != 0) {
    throw std::invalid_argument(std::to_string(segment_starts.size()) + " segment starts do not divide N = " +
                                std::to_string(intervals) + " into equal segments");
  }
  const int per_segment = intervals / segments;
  GaitTrajectory g;
  g.stance_time = z[L::stance_time(intervals)];
  g.flight_time = problem.step_time() - g.stance_time;
  std::array<double, 4> u = {z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]};
  const auto record = [&](int knot) {
    const double leg = std::hypot(u[0], u[1]);
    g.time.push_back(g.stance_time * problem.knot_fraction(knot));
    g.knots.push_back({u[0], u[1], u[2], u[3]});
    g.leg_force.push_back(z[L::kForce0 + knot]);
    g.leg_length.push_back(leg);
    g.leg_speed.push_back((u[0] * u[2] + u[1] * u[3]) / leg);
  };
  record(0);
  const stance::Gravity gravity{problem.gravity_x(), problem.gravity_y()};
  for (int k = 0; k < intervals; ++k) {
    const double h = g.stance_time * (problem.knot_fraction(k + 1) - problem.knot_fraction(k));
    const double force_a = z[L::kForce0 + k], force_b = z[L::kForce0 + k + 1];
    if (!std::isinf(problem.tendon_stiffness)) {
      // The same motion from the same state: only the work's integrand differs.
      std::array<double, 4> muscle = u;
      const stance::ExactWork m =
          stance::IntegrateExact(force_a, force_b, h, gravity, muscle, problem.tendon_stiffness);
      g.muscle_positive_work += m.positive;
      g.muscle_negative_work += m.negative;
    }
    const stance::ExactWork w = stance::IntegrateExact(force_a, force_b, h, gravity, u);
    g.positive_work += w.positive;
    g.negative_work += w.negative;
    if ((k + 1) % per_segment == 0 && k + 1 < intervals) {
      const MassState& s = segment_starts[(k + 1) / per_segment - 1];
      u = {s.x, s.y, s.xdot, s.ydot};
    }
    record(k + 1);
  }
  g.takeoff = g.knots.back();
  const double tf = g.flight_time;
  const auto [x, y, xdot, ydot] = BallisticFlight(u.data(), tf, gravity.x, gravity.y);
  g.touchdown_next = {x, y, xdot, ydot};
  if (std::isinf(problem.tendon_stiffness)) {
    g.muscle_positive_work = g.positive_work;
    g.muscle_negative_work = g.negative_work;
  } else {
    // The force jumps from 0 to F_0 at touchdown and from F_N to 0 at liftoff: the muscle loads the
    // spring, then lets it unload, each at the spring's energy F^2/(2k).
    const double compliance = problem.tendon_compliance();
    g.muscle_positive_work += TendonEnergy(z[L::kForce0], compliance);
    g.muscle_negative_work -= TendonEnergy(z[L::kForce0 + intervals], compliance);
  }
  // The cost is the actuator's: the muscle's works (the leg's for the rigid leg, bit for bit).
  g.cost = g.muscle_positive_work / problem.step_length;
  g.cost_negative = -g.muscle_negative_work / problem.step_length;
  g.cost_weighted = problem.unweighted() ? g.cost : WeightedCost(problem, g.cost, g.cost_negative);
  return g;
}

}  // namespace gaitopt
