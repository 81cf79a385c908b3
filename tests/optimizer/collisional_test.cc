// The analytic collisional costs against independent computations.
#include <gtest/gtest.h>

#include <boost/math/quadrature/tanh_sinh.hpp>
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

TEST(CollisionalTest, RejectsImpossibleGeometry) {
  EXPECT_THROW(InvertedPendulumWalk(0.5, 2.0), std::invalid_argument);
  EXPECT_THROW(InvertedPendulumWalk(-1.0, 0.5), std::invalid_argument);
}

}  // namespace
}  // namespace gaitopt
