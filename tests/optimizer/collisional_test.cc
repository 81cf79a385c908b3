// The analytic collisional costs against independent computations.
#include <gtest/gtest.h>

#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "optimizer/optimizer.h"

namespace gaitopt {
namespace {

TEST(CollisionalTest, ArcTimeOfTheWalkIsThePeriodByQuadrature) {
  // The closed form (elliptic integrals) gives V_I such that the arc from -phi to +phi takes D/V;
  // check it against tanh-sinh quadrature of T = int dtheta / sqrt(V_I^2 + 2 (cos phi - cos theta)).
  boost::math::quadrature::tanh_sinh<double> quadrature;
  for (double speed : {0.2, 0.5, 0.9, 1.4}) {
    for (double step : {0.1, 0.5, 1.0, 1.6}) {
      const CollisionalWalk walk = InvertedPendulumWalk(speed, step);
      const double phi = walk.half_angle, vi2 = walk.pushoff_speed * walk.pushoff_speed;
      const double time = quadrature.integrate(
          [&](double theta) { return 1.0 / std::sqrt(vi2 + 2.0 * (std::cos(phi) - std::cos(theta))); }, -phi,
          phi);
      EXPECT_NEAR(time, step / speed, 1e-10 * step / speed) << "V = " << speed << ", D = " << step;
    }
  }
}

TEST(CollisionalTest, WalkCostIsThePushOffWorkPerDistance) {
  // Push-off along the trailing leg then heel strike along the leading leg turn the velocity by
  // 2 phi; the push-off adds V_I^2 tan^2(phi) / 2 (docs/collisional.md, W1-W2).
  const CollisionalWalk walk = InvertedPendulumWalk(0.6, 0.7);
  const double work = 0.5 * std::pow(walk.pushoff_speed * std::tan(walk.half_angle), 2);
  EXPECT_NEAR(walk.cost, work / 0.7, 1e-14);
}

TEST(CollisionalTest, SmallStepsWalkLikeAlexandersLimit) {
  // As D -> 0 the arc is traversed at constant speed, V_I -> V, and the leg pulls once V > 1.
  const CollisionalWalk slow = InvertedPendulumWalk(0.99, 0.01);
  const CollisionalWalk fast = InvertedPendulumWalk(1.01, 0.01);
  EXPECT_NEAR(slow.pushoff_speed, 0.99, 1e-4);
  EXPECT_TRUE(slow.feasible);
  EXPECT_FALSE(fast.feasible);
}

TEST(CollisionalTest, RunCostIsTheVerticalKineticEnergyPerDistance) {
  // A flight of D/V lands at D/(2V) vertically: (D/2V)^2 / 2 lost and regained per step D.
  for (double speed : {0.8, 1.5, 3.0}) {
    const double step = 0.6, vy = step / (2 * speed);
    EXPECT_NEAR(ImpulsiveRunCost(speed, step), 0.5 * vy * vy / step, 1e-15);
  }
}

TEST(CollisionalTest, PendularFamilyEndsAreImpulsiveRunningAndWalking) {
  for (double speed : {0.4, 0.8, 1.3}) {
    for (double step : {0.3, 0.9, 1.5}) {
      const PendularRun run = PendularRunAt(speed, step, 0.0);
      const PendularRun walk = PendularRunAt(speed, step, std::asin(0.5 * step));
      EXPECT_NEAR(run.cost / ImpulsiveRunCost(speed, step), 1.0, 1e-14) << speed << " " << step;
      EXPECT_NEAR(walk.cost / InvertedPendulumWalk(speed, step).cost, 1.0, 1e-12) << speed << " " << step;
      EXPECT_NEAR(walk.flight_time, 0.0, 1e-14);
      EXPECT_NEAR(run.arc_time, 0.0, 1e-14);
    }
  }
}

TEST(CollisionalTest, PendularRunIsPeriodic) {
  // Arc and flight fill the period; the flight is symmetric and lands on -phi of the next foot.
  const double speed = 0.7, step = 1.0;
  const PendularRun r = PendularRunAt(speed, step, 0.35);
  EXPECT_NEAR(r.arc_time + r.flight_time, step / speed, 1e-12);
  EXPECT_NEAR(r.takeoff_xdot * r.flight_time, step - 2 * std::sin(0.35), 1e-12);
  EXPECT_NEAR(r.arc_speed, r.takeoff_xdot * std::cos(0.35) - r.takeoff_ydot * std::sin(0.35), 1e-12);
}

TEST(CollisionalTest, OptimalPendularRunIsNoWorseThanItsLimits) {
  for (double speed : {0.5, 0.8, 0.95, 1.1}) {
    for (double step : {0.5, 1.0}) {
      const CollisionalGaits g = Collisional(speed, step);
      EXPECT_LE(g.pendular_running.cost, g.impulsive_running * (1 + 1e-12));
      if (g.walking.feasible) {
        EXPECT_LE(g.pendular_running.cost, g.walking.cost * (1 + 1e-12));
      }
    }
  }
  EXPECT_EQ(Collisional(0.5, 0.5).optimal, GaitLabel::kWalking);
  EXPECT_EQ(Collisional(0.7, 1.0).optimal, GaitLabel::kPendularRunning);
  EXPECT_EQ(Collisional(1.5, 0.5).optimal, GaitLabel::kImpulsiveRunning);
}

// A level walk at height h simulated: eq. (1) integrated with the leg force F = l / h that holds
// y at h (vertical balance, F1) from x = -D/2 to +D/2, with mid-stance speed v_mid.
struct LevelWalk {
  double positive_work = 0;    // accumulated [F l']^+
  double max_leg_length = 0;   // over the whole stance
  double x_end = 0, y_end = 0;
};
LevelWalk SimulateLevelWalk(double step, double h, double v_mid) {
  namespace odeint = boost::numeric::odeint;
  // x'' = x / h: x = (v_mid / omega) sinh(omega t), so x = +-D/2 at t = +-asinh(omega D / (2 v_mid)) / omega.
  const double omega = 1 / std::sqrt(h), t_half = std::asinh(omega * step / (2 * v_mid)) / omega;
  using State = std::array<double, 5>;  // x, y, xdot, ydot, positive work
  State y = {-0.5 * step, h, v_mid * std::cosh(omega * t_half), 0.0, 0.0};
  const auto rhs = [h](const State& s, State& ds, double) {
    const double l = std::hypot(s[0], s[1]), force = l / h;
    const double power = force * (s[0] * s[2] + s[1] * s[3]) / l;
    ds = {s[2], s[3], force * s[0] / l, -1 + force * s[1] / l, std::max(power, 0.0)};
  };
  LevelWalk w;
  odeint::integrate_adaptive(odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>()), rhs, y,
                             -t_half, t_half, 1e-3, [&](const State& s, double) {
                               w.max_leg_length = std::max(w.max_leg_length, std::hypot(s[0], s[1]));
                             });
  w.positive_work = y[4];
  w.x_end = y[0];
  w.y_end = y[1];
  return w;
}

TEST(CollisionalTest, FlatWalkIsTheHighestLevelWalkAndItsCostMatchesASimulation) {
  // F3: the cheapest level walk is the highest whose leg (length <= 1) reaches both feet, and its
  // cost is W+/D of the simulated stance whatever the speed (F2). Each checked on the simulation,
  // not on the closed forms: the leg length along the stance, the work at two speeds and at a
  // lower height.
  for (double step : {0.5, 1.0, 1.6}) {
    const FlatWalk flat = FlatWalking(0.8, step);
    const double h = flat.height;
    const LevelWalk w = SimulateLevelWalk(step, h, 0.6);
    EXPECT_NEAR(w.x_end, 0.5 * step, 1e-9);
    EXPECT_NEAR(w.y_end, h, 1e-9);  // F = l / h holds the height
    EXPECT_NEAR(w.positive_work / step, flat.cost, 1e-9) << "D = " << step;
    // The leg reaches the feet at full length, and no higher walk reaches them.
    EXPECT_NEAR(w.max_leg_length, 1.0, 1e-9) << "D = " << step;
    EXPECT_GT(SimulateLevelWalk(step, h * (1 + 1e-6), 0.6).max_leg_length, 1.0 + 1e-7) << "D = " << step;
    // The same work at twice the mid-stance speed (another V), more work lower down.
    EXPECT_NEAR(SimulateLevelWalk(step, h, 1.2).positive_work / step, flat.cost, 1e-9) << "D = " << step;
    EXPECT_GT(SimulateLevelWalk(step, 0.95 * h, 0.6).positive_work / step, flat.cost * 1.01) << "D = " << step;
  }
  // The paper's printed D / (8 sqrt(1 - D^2)) would be infinite at D = 1, where its Fig. 4b draws
  // a finite flat-walk cost below walking and running (docs/collisional.md, F4).
  EXPECT_TRUE(std::isfinite(FlatWalking(0.8, 1.0).cost));
}

// Least leg force along the walking arc, by integrating the inverted pendulum theta'' = sin(theta)
// from -phi at speed V_I and taking F = cos(theta) - theta'^2 (radial balance) at every step.
double MinimumArcForce(double speed, double step) {
  namespace odeint = boost::numeric::odeint;
  const CollisionalWalk walk = InvertedPendulumWalk(speed, step);
  using State = std::array<double, 2>;
  State y = {-walk.half_angle, walk.pushoff_speed};
  double least = std::cos(y[0]) - y[1] * y[1];
  auto stepper = odeint::make_dense_output(1e-12, 1e-12, odeint::runge_kutta_dopri5<State>());
  stepper.initialize(y, 0.0, 1e-3);
  while (stepper.current_state()[0] < walk.half_angle) {
    stepper.do_step([](const State& s, State& ds, double) { ds = {s[1], std::sin(s[0])}; });
    const State& s = stepper.current_state();
    if (s[0] <= walk.half_angle) least = std::min(least, std::cos(s[0]) - s[1] * s[1]);
  }
  return least;
}

TEST(CollisionalTest, WalkFeasibilityBoundaryIsWhereTheLegForceReachesZero) {
  for (double step : {0.3, 0.8, 1.2}) {
    const std::optional<double> v = AnalyticBoundaries(step).walk_feasibility;
    ASSERT_TRUE(v.has_value()) << step;
    EXPECT_GT(MinimumArcForce(*v * (1 - 1e-4), step), 0.0) << "D = " << step;
    EXPECT_LT(MinimumArcForce(*v * (1 + 1e-4), step), 0.0) << "D = " << step;
  }
  // V = 1 for small D; no compression-only walk at all beyond D = 2 sqrt(5) / 3 = 1.4907.
  EXPECT_NEAR(*AnalyticBoundaries(0.05).walk_feasibility, 1.0, 2e-3);
  EXPECT_TRUE(AnalyticBoundaries(1.48).walk_feasibility.has_value());
  EXPECT_FALSE(AnalyticBoundaries(1.50).walk_feasibility.has_value());
}

TEST(CollisionalTest, BoundariesSeparateTheAnalyticLabels) {
  const GaitBoundaries b = AnalyticBoundaries(1.0);
  ASSERT_TRUE(b.walk_to_pendular && b.pendular_to_impulsive);
  EXPECT_EQ(Collisional(*b.walk_to_pendular * 0.999, 1.0).optimal, GaitLabel::kWalking);
  EXPECT_EQ(Collisional(*b.walk_to_pendular * 1.001, 1.0).optimal, GaitLabel::kPendularRunning);
  EXPECT_EQ(Collisional(*b.pendular_to_impulsive * 0.999, 1.0).optimal, GaitLabel::kPendularRunning);
  EXPECT_EQ(Collisional(*b.pendular_to_impulsive * 1.001, 1.0).optimal, GaitLabel::kImpulsiveRunning);
}

TEST(CollisionalTest, RejectsImpossibleGeometry) {
  EXPECT_THROW(InvertedPendulumWalk(0.5, 2.0), std::invalid_argument);
  EXPECT_THROW(InvertedPendulumWalk(-1.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace gaitopt
