// The spring-mass gaits of analytic/spring_mass.h (docs/tendon.md, "Spring-mass gaits") against
// model/'s exact integration of their knot forces with the tendon: a periodic gait whose muscle
// does no work in the limit of a fine grid, and whose leg's work is the spring's.
#include "analytic/spring_mass.h"

#include <gtest/gtest.h>

#include <cmath>
#include <optional>

#include "model/trajectory.h"

namespace gaitopt {
namespace {

GaitProblem TendonProblem(double speed, double step, double stiffness, int intervals) {
  GaitProblem p;
  p.speed = speed;
  p.step_length = step;
  p.tendon_stiffness = stiffness;
  p.intervals = intervals;
  return p;
}

// Srinivasan (2011)'s case, k = 16, V = 0.39, D = 1.38, and two faster runs.
struct Case {
  double speed, step, stiffness;
};
constexpr Case kRunningCases[] = {{0.39, 1.38, 16}, {1.0, 1.0, 20}, {1.5, 1.2, 40}};

TEST(SpringMassTest, RunningGaitsCloseTheirStepAndPeriod) {
  for (const Case& c : kRunningCases) {
    const std::optional<SpringMassGait> g = SpringMassRunning(c.speed, c.step, c.stiffness);
    ASSERT_TRUE(g) << c.speed << ", " << c.step;
    // Touchdown unloaded at L0, the period D/V, the flight's rise and fall, the step.
    EXPECT_NEAR(std::hypot(g->touchdown.x, g->touchdown.y), g->rest_length, 1e-9);
    EXPECT_LE(g->rest_length, 1.0);
    EXPECT_NEAR(g->stance_time + g->flight_time, c.step / c.speed, 1e-9);
    EXPECT_NEAR(g->flight_time, -2 * g->touchdown.ydot, 1e-9);
    EXPECT_NEAR(-2 * g->touchdown.x + g->touchdown.xdot * g->flight_time, c.step, 1e-9);
    EXPECT_GT(g->flight_time, 0);
    // Energy: the spring holds at mid-stance what the mass lost in speed and height.
    const double touchdown_energy =
        0.5 * (g->touchdown.xdot * g->touchdown.xdot + g->touchdown.ydot * g->touchdown.ydot) +
        g->touchdown.y;
    const double bottom_energy =
        0.5 * g->bottom_speed * g->bottom_speed + g->bottom_height + g->leg_positive_work;
    EXPECT_NEAR(bottom_energy, touchdown_energy, 1e-9);
  }
}

TEST(SpringMassTest, TheKnotForcesAreAPeriodicGaitWithoutMuscleWorkInTheLimit) {
  // The piecewise-linear force through k (L0 - l) at the knots misses the spring's force by O(h^2)
  // and its rate by O(h): the periodicity residual falls about fourfold per doubling of N, the
  // muscle's speed l' + F'/k and so its positive work about twofold (measured: 0.51), and the leg's
  // work is the spring's.
  for (const Case& c : kRunningCases) {
    const SpringMassGait g = *SpringMassRunning(c.speed, c.step, c.stiffness);
    double previous_work = 0, previous_residual = 0;
    for (const int n : {32, 64, 128}) {
      const GaitProblem p = TendonProblem(c.speed, c.step, c.stiffness, n);
      const GaitTrajectory t = EvaluateGait(p, SpringMassDecision(p, g));
      const double residual = std::max({std::abs(t.touchdown_next.x - c.step - t.knots[0].x),
                                        std::abs(t.touchdown_next.y - t.knots[0].y),
                                        std::abs(t.touchdown_next.xdot - t.knots[0].xdot),
                                        std::abs(t.touchdown_next.ydot - t.knots[0].ydot)});
      EXPECT_LT(t.muscle_positive_work, 2.0 / n * t.positive_work) << "N = " << n;
      EXPECT_NEAR(t.positive_work, g.leg_positive_work, 0.02 * g.leg_positive_work) << "N = " << n;
      if (n > 32) {
        EXPECT_LT(t.muscle_positive_work, 0.6 * previous_work) << "N = " << n;
        EXPECT_LT(residual, 0.4 * previous_residual) << "N = " << n;
      }
      previous_work = t.muscle_positive_work;
      previous_residual = residual;
    }
  }
}

TEST(SpringMassTest, NoneWhereTheSpringCannotCarryTheStep) {
  // A bounce on a near-vertical leg lasts about half the spring's period, pi / sqrt(k) = 0.157 at
  // k = 400, however small its amplitude; at V = 2, D = 0.1 the whole step lasts 0.05. Slower, at
  // V = 0.1, the same step is a hop (the test above's properties hold there too).
  EXPECT_FALSE(SpringMassRunning(2.0, 0.1, 400));
  const std::optional<SpringMassGait> hop = SpringMassRunning(0.1, 0.1, 400);
  ASSERT_TRUE(hop);
  EXPECT_GT(hop->stance_time, 3.14159 / std::sqrt(400.0) * 0.9);
  EXPECT_NEAR(hop->stance_time + hop->flight_time, 1.0, 1e-9);
}

}  // namespace
}  // namespace gaitopt
