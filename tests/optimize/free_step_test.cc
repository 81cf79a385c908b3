// Optimize with the free step (docs/swing-cost.md, "The free step"): the three answers of one
// solve agree with each other and with the analytic free step, and no result depends on the
// thread count.
#include <gtest/gtest.h>

#include <cmath>

#include "optimize/optimize.h"

namespace gaitopt {
namespace {

// The walk at V = 0.5 with c = 0.01, k = 4 and Margaria's weights (4, 1/1.2), end-refined grids
// 8, 16, 32 with refinement, by SLSQP.
GaitProblem FreeWalk() {
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.5;
  p.end_refinement = 2;
  p.swing_cost = 0.01;
  p.free_step = true;
  p.positive_work_weight = 4;
  p.negative_work_weight = 1 / 1.2;
  return p;
}

SolveOptions Refined() {
  SolveOptions o;
  o.refine_tol = 2e-5;
  o.max_intervals = 128;
  return o;
}

TEST(FreeStepOptimizeTest, ItsAnswersAgreeWithEachOtherAndTheAnalyticFreeStep) {
  const OptimizeResult r = Optimize(FreeWalk(), Refined());
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  ASSERT_TRUE(r.answer_objective && r.free_step_analytic);
  const FreeStepChoice& analytic = r.free_step_analytic->optimum;
  EXPECT_EQ(analytic.gait, GaitLabel::kWalking);
  EXPECT_EQ(r.features.label, GaitLabel::kWalking);
  // The objective's answer against the analytic optimum (1e-4 relative), D against D* (1e-2).
  EXPECT_NEAR(r.answer_objective->value / analytic.cost, 1, 1e-4);
  EXPECT_NEAR(r.problem.step_length, analytic.step_length, 1e-2);
  // C_w's answer, through the same grids each at its own D, is C_w at D(N -> infinity) = D*: plus
  // the swing cost there it is the objective's answer (1e-4). (At the finest D, 7e-4 short of D*,
  // the swing cost is 8e-4 of the objective higher: the D of every grid counts.)
  const double swing = SwingCostPerDistance(0.5, analytic.step_length, 0.01, 4);
  EXPECT_NEAR((AnswerCostWeighted(r).value + swing) / r.answer_objective->value, 1, 1e-4);
  // And C's answer is the weights' C_w / (B1 + B2) on level ground (S2c), to the same.
  EXPECT_NEAR(AnswerCost(r).value / analytic.cost_work, 1, 1e-4);
}

TEST(FreeStepOptimizeTest, TheResultDoesNotDependOnTheThreadCount) {
  SolveOptions one = Refined(), two = Refined();
  one.jobs = 1;
  two.jobs = 2;
  const OptimizeResult a = Optimize(FreeWalk(), one), b = Optimize(FreeWalk(), two);
  ASSERT_EQ(a.solves.size(), b.solves.size());
  EXPECT_EQ(a.problem.step_length, b.problem.step_length);
  EXPECT_EQ(a.answer_objective->value, b.answer_objective->value);
  for (size_t i = 0; i < a.solves.size(); ++i) EXPECT_EQ(a.solves[i].objective, b.solves[i].objective) << i;
}

}  // namespace
}  // namespace gaitopt
