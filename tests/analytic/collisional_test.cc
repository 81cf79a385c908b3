// The analytic collisional costs against independent computations.
#include "analytic/collisional.h"

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <boost/math/quadrature/tanh_sinh.hpp>
#include <boost/numeric/odeint.hpp>
#include <cmath>
#include <optional>
#include <tuple>
#include <utility>

#include "optimize/optimize.h"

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

TEST(CollisionalTest, WalkCostIsThePushOffWorkOfTheCollisionsAsVectors) {
  // W1-W2 done numerically on vectors, without the closed form: just before push-off the mass at
  // (D/2, h) above the old foot moves at V_I perpendicular to the old leg; a push-off impulse J
  // along the old leg, then a heel strike that removes the velocity along the new leg (foot at
  // (D, 0)). J is found by bisection so that the step is periodic (final speed V_I); the cost is the
  // push-off's kinetic-energy gain per D, and the heel strike must take the same energy out.
  for (const auto& [speed, step] : {std::pair{0.6, 0.7}, std::pair{0.4, 1.2}, std::pair{0.9, 0.3}}) {
    const CollisionalWalk walk = InvertedPendulumWalk(speed, step);
    const double vi = walk.pushoff_speed, h = std::sqrt(1 - 0.25 * step * step);
    const Eigen::Vector2d e_old(0.5 * step, h), e_new(-0.5 * step, h),
        before = vi * Eigen::Vector2d(h, -0.5 * step);
    const auto after = [&](double impulse) {
      const Eigen::Vector2d v1 = before + impulse * e_old;
      return std::pair{v1, Eigen::Vector2d(v1 - v1.dot(e_new) * e_new)};
    };
    double lo = 0, hi = 10 * vi;
    for (int k = 0; k < 200; ++k) {
      const double mid = 0.5 * (lo + hi);
      (after(mid).second.norm() < vi ? lo : hi) = mid;
    }
    const auto [v1, v2] = after(0.5 * (lo + hi));
    const double pushoff = 0.5 * (v1.squaredNorm() - vi * vi),
                 heel_strike = 0.5 * (v2.squaredNorm() - v1.squaredNorm());
    EXPECT_NEAR(pushoff / step, walk.cost, 1e-12 * walk.cost) << "V = " << speed << ", D = " << step;
    EXPECT_NEAR(heel_strike, -pushoff, 1e-12 * pushoff);
    EXPECT_NEAR(v1.y(), 0.0, 1e-12);  // the intermediate velocity is horizontal (W1)
    EXPECT_NEAR(v2.dot(e_new), 0.0, 1e-12);
  }
}

TEST(CollisionalTest, SmallStepsWalkLikeAlexandersLimit) {
  // As D -> 0 the arc is traversed at constant speed, V_I -> V, and the leg pulls once V > 1.
  const CollisionalWalk slow = InvertedPendulumWalk(0.99, 0.01);
  const CollisionalWalk fast = InvertedPendulumWalk(1.01, 0.01);
  EXPECT_NEAR(slow.pushoff_speed, 0.99, 1e-4);
  EXPECT_TRUE(slow.feasible);
  EXPECT_FALSE(fast.feasible);
}

TEST(CollisionalTest, RunCostIsTheBounceEnergyOfASimulatedFlight) {
  // A flight integrated from the ground with vertical take-off speed v_y (odeint, y'' = -1) must
  // land after the step period D/V; v_y by bisection on the landing height. The bounce reverses
  // v_y, absorbing and then returning v_y^2 / 2: the cost is that per D.
  namespace odeint = boost::numeric::odeint;
  for (double speed : {0.8, 1.5, 3.0}) {
    const double step = 0.6, period = step / speed;
    const auto landing_height = [&](double vy) {
      std::array<double, 2> s = {0.0, vy};
      odeint::integrate_adaptive(
          odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_dopri5<std::array<double, 2>>()),
          [](const std::array<double, 2>& u, std::array<double, 2>& du, double) {
            du = {u[1], -1.0};
          },
          s, 0.0, period, 1e-3);
      return s[0];
    };
    double lo = 0, hi = 10;
    for (int k = 0; k < 100; ++k) {
      const double mid = 0.5 * (lo + hi);
      (landing_height(mid) < 0 ? lo : hi) = mid;
    }
    const double vy = 0.5 * (lo + hi);
    EXPECT_NEAR(ImpulsiveRunCost(speed, step), 0.5 * vy * vy / step, 1e-10 * ImpulsiveRunCost(speed, step));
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
  double positive_work = 0;   // accumulated [F l']^+
  double max_leg_length = 0;  // over the whole stance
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
  odeint::integrate_adaptive(odeint::make_controlled(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>()), rhs,
                             y, -t_half, t_half, 1e-3, [&](const State& s, double) {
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
    EXPECT_GT(SimulateLevelWalk(step, 0.95 * h, 0.6).positive_work / step, flat.cost * 1.01)
        << "D = " << step;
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

// ---- On a slope (docs/collisional.md, S3-S18) ------------------------------------------------

// Points uphill and downhill, steep enough that the arc does not pass its top at G = 0.45 (phi of
// D = 0.6 is 0.30).
const double kSlopePoints[][3] = {{0.5, 0.5, 0.03}, {0.5, 0.5, -0.1},  {0.3, 0.6, -0.3}, {0.4, 1.0, 0.3},
                                  {0.8, 1.3, -0.2}, {0.35, 0.6, 0.45}, {0.9, 0.6, -0.45}};

TEST(CollisionalSlopeTest, TheWalksArcTimeIsThePeriodByQuadrature) {
  // The arc from psi0 = -phi - G to psi1 = phi - G (from the true vertical) with energy
  // v^2 + 2 cos psi conserved (S3): T = int dpsi / sqrt(v0^2 + 2 (cos psi0 - cos psi)) = D/V, by
  // tanh-sinh quadrature, independent of the elliptic and substituted forms; and S4,
  // v0^2 - v1^2 = 2 D sin G.
  boost::math::quadrature::tanh_sinh<double> quadrature;
  for (const auto& [speed, step, slope] : kSlopePoints) {
    const SlopeWalk w = InvertedPendulumWalkOnSlope(speed, step, slope);
    const double psi0 = -w.half_angle - slope, psi1 = w.half_angle - slope;
    const double v0 = w.heelstrike_speed;
    const double time = quadrature.integrate(
        [&](double psi) { return 1.0 / std::sqrt(v0 * v0 + 2.0 * (std::cos(psi0) - std::cos(psi))); }, psi0,
        psi1);
    EXPECT_NEAR(time, step / speed, 1e-9 * step / speed)
        << "V = " << speed << ", D = " << step << ", G = " << slope;
    EXPECT_NEAR(v0 * v0 - w.pushoff_speed * w.pushoff_speed, 2 * step * std::sin(slope), 1e-12);
  }
}

TEST(CollisionalSlopeTest, TheWalksWorksAreItsImpulsesAsVectors) {
  // In the ground frame: before push-off the mass at (D/2, h) from the old foot moves at v1
  // across the old leg; the push-off P along the old leg, then the heel strike that removes the
  // velocity along the new leg (foot at (D, 0)) must leave v0 across the new leg, the arc's start
  // speed. Each impulse's kinetic-energy change is its work; W+ + W- = D sin G (S2a).
  for (const auto& [speed, step, slope] : kSlopePoints) {
    const SlopeWalk w = InvertedPendulumWalkOnSlope(speed, step, slope);
    const double h = std::sqrt(1 - 0.25 * step * step);
    const Eigen::Vector2d e_old(0.5 * step, h), e_new(-0.5 * step, h);
    const Eigen::Vector2d before = w.pushoff_speed * Eigen::Vector2d(h, -0.5 * step);
    const Eigen::Vector2d pushed = before + w.pushoff_impulse * e_old;
    const Eigen::Vector2d landed = pushed - pushed.dot(e_new) * e_new;
    SCOPED_TRACE("V = " + std::to_string(speed) + ", D = " + std::to_string(step) +
                 ", G = " + std::to_string(slope));
    EXPECT_NEAR(landed.norm(), w.heelstrike_speed, 1e-12);
    EXPECT_NEAR(pushed.dot(e_new), -w.heelstrike_impulse, 1e-12);
    EXPECT_NEAR(0.5 * (pushed.squaredNorm() - before.squaredNorm()), w.positive_work, 1e-12);
    EXPECT_NEAR(0.5 * (landed.squaredNorm() - pushed.squaredNorm()), w.negative_work, 1e-12);
    EXPECT_NEAR(w.positive_work + w.negative_work, step * std::sin(slope), 1e-12);
  }
}

TEST(CollisionalSlopeTest, AtZeroSlopeTheyAreLevelGroundsAndUphillIsDownhillPlusSinG) {
  for (const auto& [speed, step] : {std::pair{0.5, 0.5}, std::pair{0.3, 1.2}, std::pair{0.9, 0.3}}) {
    const SlopeWalk w = InvertedPendulumWalkOnSlope(speed, step, 0);
    const CollisionalWalk level = InvertedPendulumWalk(speed, step);
    EXPECT_NEAR(w.cost, level.cost, 1e-14 * level.cost);
    EXPECT_NEAR(w.pushoff_speed, level.pushoff_speed, 1e-14);
    EXPECT_EQ(w.feasible, level.feasible);
    EXPECT_NEAR(ImpulsiveRunOnSlope(speed, step, 0).cost, ImpulsiveRunCost(speed, step), 1e-15);
    EXPECT_FALSE(PassiveWalking(step, 0).exists);
  }
  // S2e, branch by branch: C(G) - C(-G) = sin G.
  for (const auto& [speed, step, slope] : kSlopePoints) {
    EXPECT_NEAR(InvertedPendulumWalkOnSlope(speed, step, slope).cost -
                    InvertedPendulumWalkOnSlope(speed, step, -slope).cost,
                std::sin(slope), 1e-11);
    EXPECT_NEAR(ImpulsiveRunOnSlope(speed, step, slope).cost - ImpulsiveRunOnSlope(speed, step, -slope).cost,
                std::sin(slope), 1e-14);
  }
}

TEST(CollisionalSlopeTest, ThePassiveWalkHasNoPushOffAtItsSpeedAndLiesInItsBand) {
  // At V_passive(D, G) the walk's push-off vanishes and so does C (S17); the speeds and the band of
  // D are docs/collisional.md's (S18, from tests/analytic/collisional_slope_ref.py, 4 digits).
  const double table[][3] = {{0.5, -0.1, 0.5697}, {0.5, -0.2, 0.8297}, {1.0, -0.2, 0.2799}};
  for (const auto& [step, slope, speed] : table) {
    const PassiveWalk p = PassiveWalking(step, slope);
    ASSERT_TRUE(p.exists) << "D = " << step << ", G = " << slope;
    EXPECT_NEAR(*p.speed, speed, 5e-5);
    const SlopeWalk w = InvertedPendulumWalkOnSlope(*p.speed, step, slope);
    EXPECT_NEAR(w.pushoff_impulse, 0.0, 1e-9);
    EXPECT_NEAR(w.cost, 0.0, 1e-15);
    EXPECT_NEAR(w.heelstrike_speed, p.heelstrike_speed, 1e-9);
  }
  EXPECT_FALSE(PassiveWalking(1.0, -0.1).exists);  // above the band at G = -0.1
  EXPECT_FALSE(PassiveWalking(0.5, 0.1).exists);   // uphill
  // The band at G = -0.05: D in [0.1007, 0.6981].
  EXPECT_FALSE(PassiveWalking(0.095, -0.05).exists);
  EXPECT_TRUE(PassiveWalking(0.105, -0.05).exists);
  EXPECT_TRUE(PassiveWalking(0.69, -0.05).exists);
  EXPECT_FALSE(PassiveWalking(0.71, -0.05).exists);
}

TEST(CollisionalSlopeTest, ThePendularFamilyIsLevelGroundsAtZeroSlopeAndMirrorsUnderReversal) {
  // At G = 0 the optimum over t_f is P1-P4's over phi (alpha = beta = phi), found independently
  // (Brent in phi); S2e: the member at -G is (beta, alpha) with the works exchanged, so the
  // optima differ by sin G; W+ + W- = D sin G on every member.
  for (const auto& [speed, step] : {std::pair{0.7, 1.0}, std::pair{0.8, 1.3}, std::pair{1.0, 1.5}}) {
    const std::optional<SlopePendularRun> r = OptimalPendularRunOnSlope(speed, step, 0);
    ASSERT_TRUE(r.has_value());
    const PendularRun level = OptimalPendularRun(speed, step);
    EXPECT_NEAR(r->cost, level.cost, 1e-9 * level.cost) << "V = " << speed << ", D = " << step;
    EXPECT_NEAR(r->heelstrike_angle, r->pushoff_angle, 1e-9);
    EXPECT_NEAR(r->heelstrike_angle, level.angle, 1e-4);  // a flat minimum: the angle to ~sqrt(eps)
  }
  for (const auto& [speed, step, slope] : {std::tuple{0.7, 1.0, 0.05}, std::tuple{0.8, 1.3, 0.2}}) {
    const std::optional<SlopePendularRun> up = OptimalPendularRunOnSlope(speed, step, slope);
    const std::optional<SlopePendularRun> down = OptimalPendularRunOnSlope(speed, step, -slope);
    ASSERT_TRUE(up && down);
    EXPECT_NEAR(up->cost - down->cost, std::sin(slope), 1e-9);
    EXPECT_NEAR(up->heelstrike_angle, down->pushoff_angle, 1e-6);
    EXPECT_NEAR(up->positive_work, -down->negative_work, 1e-9);
    for (const auto* m : {&*up, &*down}) {
      EXPECT_NEAR(m->positive_work + m->negative_work, step * std::sin(m == &*up ? slope : -slope), 1e-12);
    }
  }
}

TEST(CollisionalSlopeTest, BoundariesSeparateTheSlopesLabels) {
  // On a slope the same scan of CollisionalOnSlope's labels, and at G = 0 the level one.
  for (const double slope : {0.05, -0.05}) {
    const GaitBoundaries b = AnalyticBoundaries(0.6, slope);
    ASSERT_TRUE(b.walk_to_pendular && b.pendular_to_impulsive) << "G = " << slope;
    EXPECT_EQ(CollisionalOnSlope(*b.walk_to_pendular * 0.999, 0.6, slope).optimal, GaitLabel::kWalking);
    EXPECT_EQ(CollisionalOnSlope(*b.walk_to_pendular * 1.001, 0.6, slope).optimal,
              GaitLabel::kPendularRunning);
    EXPECT_EQ(CollisionalOnSlope(*b.pendular_to_impulsive * 0.999, 0.6, slope).optimal,
              GaitLabel::kPendularRunning);
    EXPECT_EQ(CollisionalOnSlope(*b.pendular_to_impulsive * 1.001, 0.6, slope).optimal,
              GaitLabel::kImpulsiveRunning);
    ASSERT_TRUE(b.walk_feasibility.has_value());
    EXPECT_GE(InvertedPendulumWalkOnSlope(*b.walk_feasibility * 0.999, 0.6, slope).least_leg_force, 0);
    EXPECT_LT(InvertedPendulumWalkOnSlope(*b.walk_feasibility * 1.001, 0.6, slope).least_leg_force, 0);
  }
  EXPECT_EQ(*AnalyticBoundaries(0.6, 0.0).walk_to_pendular, *AnalyticBoundaries(0.6).walk_to_pendular);
}

// G_p is defined by the walk's push-off vanishing (S8); S17 gives the passive walk's speed by a
// different route (the heel strike's loss equal to gravity's work). They must agree.
TEST(CollisionalSlopeTest, ThePassiveSlopeIsWhereThePassiveWalkHasThatSpeed) {
  for (const auto& [v, d] : {std::pair{0.45, 0.65}, {0.4, 0.6}, {0.5, 0.5}, {0.3, 0.4}}) {
    const std::optional<double> g = PassiveSlope(v, d);
    ASSERT_TRUE(g) << v << " " << d;
    EXPECT_LT(*g, 0);
    EXPECT_NEAR(InvertedPendulumWalkOnSlope(v, d, *g).pushoff_impulse, 0, 1e-12);
    const PassiveWalk passive = PassiveWalking(d, *g);
    ASSERT_TRUE(passive.speed);
    EXPECT_NEAR(*passive.speed, v, 1e-9) << v << " " << d;
  }
  // docs/collisional.md, S21's table (the Python reference): G_p = -0.104 at (0.45, 0.65).
  EXPECT_NEAR(*PassiveSlope(0.45, 0.65), -0.104, 5e-4);
  // Faster than the passive walk on the steepest slope (V_passive(0.5, -0.5) = 1.31): none.
  EXPECT_FALSE(PassiveSlope(2.0, 0.5));
}

// S21's table, computed by the independent Python reference (tests/analytic/collisional_slope_ref.py),
// to the digits docs/collisional.md prints: Margaria's weights (4, 1/1.2), G in [-0.3, 0.3].
TEST(CollisionalSlopeTest, TheLeastWeightedCostOverSlopesIsTheReferencesTable) {
  struct Row {
    double speed, step, slope, cost_weighted, level_cost_weighted;
  };
  for (const Row& row : {Row{0.40, 0.60, -0.050, 0.0522, 0.0914}, Row{0.45, 0.65, -0.068, 0.0716, 0.1255},
                         Row{0.50, 0.70, -0.091, 0.0959, 0.1682}, Row{0.40, 0.70, -0.067, 0.0706, 0.1238},
                         Row{0.50, 0.60, -0.070, 0.0730, 0.1280}}) {
    const WeightedSlopeMinimum m = LeastWeightedCostOverSlopes(row.speed, row.step, 4.0, 1 / 1.2, -0.3, 0.3);
    EXPECT_NEAR(m.slope, row.slope, 1e-3) << row.speed << " " << row.step;
    EXPECT_NEAR(m.cost_weighted, row.cost_weighted, 1e-4) << row.speed << " " << row.step;
    EXPECT_EQ(m.gait, GaitLabel::kWalking);
    // S2c at the minimum, and the minimum lies between the passive slope and level ground.
    EXPECT_NEAR(m.cost_weighted, (4.0 + 1 / 1.2) * m.cost - std::sin(m.slope) / 1.2, 1e-15);
    EXPECT_GT(m.slope, *PassiveSlope(row.speed, row.step));
    const SlopeCollisionalGaits level = CollisionalOnSlope(row.speed, row.step, 0.0);
    EXPECT_NEAR((4.0 + 1 / 1.2) * level.optimal_cost, row.level_cost_weighted, 1e-4);
    EXPECT_LT(m.cost_weighted, (4.0 + 1 / 1.2) * level.optimal_cost);
  }
}

// At slow speeds and long steps the period residual is a difference of times of order D/V, and
// near the top of a slow arc its rounding floor grows: the family's continuation once stopped at
// t_f = 0.92 D/V there and reported a pendular run 120 times too dear. Near level ground it must be
// the level family's optimum (by phi, docs/collisional.md S16 at G = 0), and complete.
TEST(CollisionalSlopeTest, SlowLongStepsFollowTheFamilyToTheLevelOptimum) {
  // At (0.1, 1.35) the continuation passes the optimum (t_f = 0.026 D/V) but stops before the walk.
  for (const auto& [speed, step, complete] :
       {std::tuple{0.1, 1.35, false}, {0.15, 1.2, true}, {0.2, 1.5, true}}) {
    const PendularRun level = OptimalPendularRun(speed, step);
    for (double slope : {-1e-4, 1e-4}) {
      const std::optional<SlopePendularRun> run = OptimalPendularRunOnSlope(speed, step, slope);
      ASSERT_TRUE(run) << speed << " " << step << " " << slope;
      EXPECT_EQ(run->complete, complete) << speed << " " << step << " " << slope;
      // dC/dG is of order 1 here (S2e: C(G) - C(-G) = sin G), so 1e-4 of slope moves C by ~1e-4.
      EXPECT_NEAR(run->cost, level.cost, 1e-3 * level.cost + 2e-4) << speed << " " << step << " " << slope;
    }
  }
  // Slower and longer still, t_f turns back along the family: the cheapest member found is
  // reported and flagged as only an upper bound.
  const std::optional<SlopePendularRun> folded = OptimalPendularRunOnSlope(0.1, 1.9, -0.1);
  ASSERT_TRUE(folded);
  EXPECT_FALSE(folded->complete);
}

// One whole step of a slope's pendular run (S16), simulated: the rigid unit arc by Dormand-Prince
// from the heel strike at theta = -alpha with speed u0 to the push-off angle beta (theta'' =
// sin(theta - G) in the ground's frame, gravity (-sin G, -cos G)), the push-off J along the leg, the
// ballistic flight of t_f, and the heel strike on the next foot D along the ground. The flight must
// land the mass at leg length 1 and angle -alpha there, with tangential speed u0 again (periodic),
// after the step period D/V; the works are the impulses' kinetic energies, and add up to D sin G.
TEST(CollisionalSlopeTest, ASimulatedStepOfThePendularRunIsPeriodic) {
  namespace odeint = boost::numeric::odeint;
  using State = std::array<double, 2>;
  for (const auto& [speed, step, slope] :
       {std::tuple{0.7, 1.0, 0.05}, {0.7, 1.0, -0.05}, {1.0, 0.5, -0.2}, {0.8, 0.8, 0.1}, {0.5, 0.5, -0.1}}) {
    const std::optional<SlopePendularRun> run = OptimalPendularRunOnSlope(speed, step, slope);
    ASSERT_TRUE(run) << speed << " " << step << " " << slope;
    const double alpha = run->heelstrike_angle, beta = run->pushoff_angle;
    // The arc, to the push-off angle.
    State y = {-alpha, run->arc_entry_speed};
    double t = 0;
    auto stepper = odeint::make_dense_output(1e-13, 1e-13, odeint::runge_kutta_dopri5<State>());
    const auto arc = [slope](const State& s, State& ds, double) { ds = {s[1], std::sin(s[0] - slope)}; };
    stepper.initialize(y, 0.0, 1e-3);
    while (stepper.current_state()[0] < beta) stepper.do_step(arc);
    // Locate theta = beta inside the last step by bisection on the dense output.
    double lo = stepper.previous_time(), hi = stepper.current_time();
    for (int i = 0; i < 200 && hi - lo > 1e-15; ++i) {
      const double mid = 0.5 * (lo + hi);
      stepper.calc_state(mid, y);
      (y[0] < beta ? lo : hi) = mid;
    }
    t = 0.5 * (lo + hi);
    stepper.calc_state(t, y);
    EXPECT_NEAR(y[1], run->arc_exit_speed, 1e-9);
    // Push-off along the leg, flight under gravity, landing on the next foot at (D, 0).
    const double gx = -std::sin(slope), gy = -std::cos(slope), tf = run->flight_time;
    const double vx = y[1] * std::cos(beta) + run->pushoff_impulse * std::sin(beta);
    const double vy = -y[1] * std::sin(beta) + run->pushoff_impulse * std::cos(beta);
    const double x = std::sin(beta) + vx * tf + 0.5 * gx * tf * tf,
                 yy = std::cos(beta) + vy * tf + 0.5 * gy * tf * tf;
    EXPECT_NEAR(x, step - std::sin(alpha), 1e-9) << speed << " " << step << " " << slope;
    EXPECT_NEAR(yy, std::cos(alpha), 1e-9) << speed << " " << step << " " << slope;
    EXPECT_NEAR(t + tf, step / speed, 1e-8 * step / speed);
    const double wx = vx + gx * tf, wy = vy + gy * tf;
    // At the new foot the leg points from it to the mass, (-sin alpha, cos alpha); theta grows along
    // (cos alpha, sin alpha).
    const double tangential = wx * std::cos(alpha) + wy * std::sin(alpha);
    const double inward = -(-wx * std::sin(alpha) + wy * std::cos(alpha));
    EXPECT_NEAR(tangential, run->arc_entry_speed, 1e-9);
    EXPECT_NEAR(inward, run->heelstrike_impulse, 1e-9);
    EXPECT_NEAR(run->positive_work, 0.5 * run->pushoff_impulse * run->pushoff_impulse, 1e-15);
    EXPECT_NEAR(run->negative_work, -0.5 * inward * inward, 1e-9);
    EXPECT_NEAR(run->positive_work + run->negative_work, step * std::sin(slope), 1e-9);
    EXPECT_TRUE(run->feasible);
  }
}

// AnalyticOptimum is Collisional on level ground, bit for bit, and the slope's optimum on a slope,
// flagged at the lower bound where the slope's optimum reaches max(0, sin G).
TEST(AnalyticOptimumTest, IsTheLevelOrTheSlopesCollisionalOptimum) {
  const CollisionalGaits level = AnalyticOptimum(0.7, 1.0, 0.0), direct = Collisional(0.7, 1.0);
  EXPECT_EQ(level.optimal_cost, direct.optimal_cost);
  EXPECT_EQ(level.optimal, direct.optimal);
  EXPECT_EQ(level.pendular_running.angle, direct.pendular_running.angle);
  EXPECT_FALSE(level.optimum_at_lower_bound);
  for (const double slope : {-0.1, 0.1}) {
    const CollisionalGaits g = AnalyticOptimum(0.5, 0.5, slope);
    const SlopeCollisionalGaits s = CollisionalOnSlope(0.5, 0.5, slope);
    EXPECT_EQ(g.optimal_cost, s.optimal_cost);
    EXPECT_EQ(g.optimal, s.optimal);
    ASSERT_TRUE(s.walking.has_value());
    EXPECT_EQ(g.walking.cost, s.walking->cost);
    EXPECT_EQ(g.walking.pushoff_speed, s.walking->pushoff_speed);
    EXPECT_EQ(g.impulsive_running, s.impulsive_running.cost);
    EXPECT_TRUE(std::isnan(g.flat_walking.cost));
    // (0.5, 0.5): the downhill walk is passive (C = 0) and uphill C = sin G, both the lower bound.
    EXPECT_TRUE(g.optimum_at_lower_bound) << slope;
    EXPECT_NEAR(g.optimal_cost, std::max(0.0, std::sin(slope)), 1e-9);
  }
}

}  // namespace
}  // namespace gaitopt
