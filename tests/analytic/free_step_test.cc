// The free step length with a leg-swing cost (analytic/collisional.h, FreeStepCollisional;
// docs/swing-cost.md): the closed form of impulsive running's best D, the optimum's minimality, and
// the paper's limit c = 0.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "analytic/collisional.h"
#include "model/problem.h"

namespace gaitopt {
namespace {

// C_swing = c f^k / V with f = V / D: at V = 0.5, D = 0.25 (f = 2), c = 0.01, k = 4, 0.01 * 16 / 0.5.
TEST(SwingCostTest, IsThePowerAtTheStepFrequencyPerSpeed) {
  EXPECT_NEAR(SwingCostPerDistance(0.5, 0.25, 0.01, 4), 0.32, 1e-15);
  EXPECT_NEAR(SwingCostPerDistance(1.2, 0.8, 0.3, 2.5), 0.3 * std::pow(1.5, 2.5) / 1.2, 1e-15);
  EXPECT_EQ(SwingCostPerDistance(0.5, 0.25, 0, 4), 0);
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.25;
  p.swing_cost = 0.01;
  EXPECT_NEAR(p.swing_cost_per_distance(), 0.32, 1e-15);  // k = 4 by default
  p.swing_cost = -1;
  EXPECT_THROW(ValidateProblem(p), std::invalid_argument);
  p.swing_cost = 0.01;
  p.swing_exponent = 0;
  EXPECT_THROW(ValidateProblem(p), std::invalid_argument);
}

// D/(8 V^2) + c V^(k-1) / D^k is least at D* = (8 k c V^(k+1))^(1/(k+1)).
TEST(FreeStepTest, ImpulsiveRunningChoosesItsClosedFormStep) {
  for (const double v : {1.2, 1.5, 2.0}) {
    for (const double k : {2.0, 4.0}) {
      const double c = 0.01;
      const FreeStepGaits g = FreeStepCollisional(v, 0, c, k, 0.05, 1.9);
      ASSERT_TRUE(g.impulsive_running.has_value());
      const double expected = std::pow(8 * k * c * std::pow(v, k + 1), 1 / (k + 1));
      SCOPED_TRACE("V = " + std::to_string(v) + ", k = " + std::to_string(k));
      EXPECT_NEAR(g.impulsive_running->step_length, expected, 1e-6);
      EXPECT_NEAR(g.impulsive_running->cost_work, ImpulsiveRunCost(v, expected), 1e-8);
    }
  }
}

// The optimum is no dearer than any gait's own best step, and no dearer than its neighbours 0.01
// away (a minimum, not a kink passed by); its parts add up.
TEST(FreeStepTest, TheOptimumIsTheLeastOverStepsAndGaits) {
  for (const double v : {0.3, 0.5, 0.8, 1.1, 1.6}) {
    SCOPED_TRACE("V = " + std::to_string(v));
    const double c = 0.02, k = 4;
    const FreeStepGaits g = FreeStepCollisional(v, 0, c, k, 0.05, 1.9);
    const FreeStepChoice& o = g.optimum;
    for (const auto& gait : {g.walking, g.impulsive_running, g.pendular_running}) {
      if (gait) {
        EXPECT_LE(o.cost, gait->cost + 1e-12);
      }
    }
    EXPECT_NEAR(o.cost, o.cost_work + o.cost_swing, 1e-15);
    EXPECT_NEAR(o.cost_work, Collisional(v, o.step_length).optimal_cost, 1e-12);
    EXPECT_EQ(o.gait, Collisional(v, o.step_length).optimal);
    for (const double d : {o.step_length - 0.01, o.step_length + 0.01}) {
      const double there = Collisional(v, d).optimal_cost + SwingCostPerDistance(v, d, c, k);
      EXPECT_LE(o.cost, there);
    }
    EXPECT_FALSE(o.at_lower_bound || o.at_upper_bound);
  }
}

// c = 0 is the paper: the work alone falls with D (C_walk ~ D^3 V^2 / 8 for short steps), so the
// chosen step is the range's lower end, and flagged so; a reversed range is refused.
TEST(FreeStepTest, WithoutASwingCostTheShortestStepWins) {
  const FreeStepGaits g = FreeStepCollisional(0.5, 0, 0, 4, 0.05, 1.9);
  EXPECT_TRUE(g.optimum.at_lower_bound);
  EXPECT_NEAR(g.optimum.step_length, 0.05, 1e-6);
  EXPECT_THROW(FreeStepCollisional(0.5, 0, 0.01, 4, 1.0, 0.5), std::invalid_argument);
  EXPECT_THROW(FreeStepCollisional(0.5, 0, 0.01, 4, 0.1, 2.0), std::invalid_argument);
  EXPECT_THROW(FreeStepCollisional(0.5, 0, -0.01, 4, 0.1, 1.0), std::invalid_argument);
  EXPECT_THROW(FreeStepCollisional(0.5, 0, 0.01, 0, 0.1, 1.0), std::invalid_argument);
}

}  // namespace
}  // namespace gaitopt
