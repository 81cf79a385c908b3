// The optimiser discovers the paper's three gaits, and its costs converge to the analytic ones.
#include <gtest/gtest.h>

#include <cmath>

#include "optimizer/optimizer.h"

namespace gaitopt {
namespace {

OptimizeResult Solve(double speed, double step) {
  GaitProblem p;
  p.speed = speed;
  p.step_length = step;
  SolveOptions o;  // N = 8, 16, 32; 4 starts per grid, seed 1
  return Optimize(p, o);
}

GaitLabel LabelOf(const GaitProblem& base, const SolveRecord& r) {
  GaitProblem p = base;
  p.intervals = r.intervals;
  return ClassifyGait(p, EvaluateGait(p, r.z)).label;
}

TEST(SolveTest, SlowShortStepsWalkAndExtrapolateToTheCollisionalWalk) {
  const OptimizeResult r = Solve(0.5, 0.5);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.features.label, GaitLabel::kWalking);
  for (const SolveRecord& s : r.solves) {
    EXPECT_EQ(s.status, SolveStatus::kConverged) << StartKindName(s.start) << " N = " << s.intervals;
    EXPECT_EQ(LabelOf(r.problem, s), GaitLabel::kWalking) << StartKindName(s.start) << " N = " << s.intervals;
  }
  const double analytic = InvertedPendulumWalk(0.5, 0.5).cost;
  ASSERT_TRUE(r.cost_extrapolated_quadratic && r.cost_extrapolated);
  // The paper's linear extrapolation reached ~1e-3; the quadratic fit in 1/N through N = 8, 16, 32
  // reaches 5e-4 here (README, "Convergence").
  EXPECT_NEAR(*r.cost_extrapolated_quadratic / analytic, 1.0, 1e-3);
  EXPECT_NEAR(*r.cost_extrapolated / analytic, 1.0, 2e-3);
  // Finite N costs approach from above.
  EXPECT_GT(r.trajectory.cost, analytic);
}

TEST(SolveTest, FastShortStepsRunImpulsively) {
  const OptimizeResult r = Solve(1.5, 0.5);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.features.label, GaitLabel::kImpulsiveRunning);
  EXPECT_NEAR(r.trajectory.stance_time, r.problem.min_stance, 1e-9);
  EXPECT_EQ(r.features.force_pulses, 1);
  EXPECT_NEAR(r.trajectory.cost / ImpulsiveRunCost(1.5, 0.5), 1.0, 0.01);
}

TEST(SolveTest, IntermediateSpeedLongStepsRunPendularly) {
  const OptimizeResult r = Solve(0.7, 1.0);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.features.label, GaitLabel::kPendularRunning);
  EXPECT_GT(r.features.flight_fraction, 0.05);   // a flight phase
  EXPECT_GT(r.features.pendular_fraction, 0.5);  // and a pendulum phase
  // Cheaper than both collisional extremes at this point.
  EXPECT_LT(*r.cost_extrapolated, InvertedPendulumWalk(0.7, 1.0).cost);
  EXPECT_LT(*r.cost_extrapolated, ImpulsiveRunCost(0.7, 1.0));
}

TEST(SolveTest, AnImpossibleForceBoundIsReportedNotConverged) {
  // The leg must carry the weight on average: F_max below 1 admits no periodic gait.
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.5;
  p.force_max = 0.5;
  SolveOptions o;
  o.intervals = {8};
  o.starts = 2;
  const OptimizeResult r = Optimize(p, o);
  EXPECT_NE(r.status, SolveStatus::kConverged);
  EXPECT_GT(r.max_violation, o.feasibility_tol);
  EXPECT_FALSE(r.cost_extrapolated.has_value());
}

TEST(SolveTest, ExtrapolationIsExactOnPolynomialsInOneOverN) {
  const std::vector<int> n = {8, 16, 32};
  std::vector<double> linear, quadratic;
  for (int k : n) {
    linear.push_back(0.02 + 0.3 / k);
    quadratic.push_back(0.02 + 0.3 / k - 0.7 / (k * k));
  }
  EXPECT_NEAR(ExtrapolateCost(n, linear, 1), 0.02, 1e-15);
  EXPECT_NEAR(ExtrapolateCost(n, quadratic, 2), 0.02, 1e-14);
  EXPECT_THROW(ExtrapolateCost({8}, {0.1}, 1), std::invalid_argument);
}

TEST(SolveTest, ResamplingKeepsThePiecewiseLinearForce) {
  GaitProblem coarse;
  coarse.intervals = 4;
  GaitProblem fine = coarse;
  fine.intervals = 8;
  const Eigen::VectorXd z = RandomStart(coarse, 5, 0);
  const Eigen::VectorXd w = ResampleDecision(z, fine);
  for (int i = 0; i <= 4; ++i) EXPECT_EQ(w[DecisionLayout::kForce0 + 2 * i], z[DecisionLayout::kForce0 + i]);
  EXPECT_DOUBLE_EQ(w[DecisionLayout::kForce0 + 1],
                   0.5 * (z[DecisionLayout::kForce0] + z[DecisionLayout::kForce0 + 1]));
  EXPECT_EQ(w[DecisionLayout::stance_time(8)], z[DecisionLayout::stance_time(4)]);
}

TEST(SolveTest, StartsAreReproducible) {
  GaitProblem p;
  EXPECT_EQ(RandomStart(p, 42, 3), RandomStart(p, 42, 3));
  EXPECT_NE(RandomStart(p, 42, 3), RandomStart(p, 43, 3));
}

}  // namespace
}  // namespace gaitopt
