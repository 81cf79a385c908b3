// The extrapolation in 1/n, the observed order, the answer's warnings and the one judge of a solve.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <tuple>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "tests/optimize/problems.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

TEST(SolveTest, ExtrapolationIsExactOnPolynomialsInOneOverN) {
  const std::vector<double> n = {8, 16, 32};
  std::vector<double> linear, quadratic;
  for (double k : n) {
    linear.push_back(0.02 + 0.3 / k);
    quadratic.push_back(0.02 + 0.3 / k - 0.7 / (k * k));
  }
  EXPECT_NEAR(ExtrapolateCost(n, linear, 1), 0.02, 1e-15);
  EXPECT_NEAR(ExtrapolateCost(n, quadratic, 2), 0.02, 1e-14);
  EXPECT_THROW(ExtrapolateCost({8}, {0.1}, 1), std::invalid_argument);
}

TEST(SolveTest, ObservedOrderRecoversThePowerOfN) {
  // C = C_inf + a N^-p on doubling and on uneven grids gives p back; a series that turns, or one
  // that no longer changes, has none.
  for (const std::vector<double>& n : {std::vector<double>{8, 16, 32}, std::vector<double>{10, 24, 40.5}}) {
    for (double p : {0.5, 1.0, 2.0, 3.0}) {
      std::vector<double> costs;
      for (double k : n) costs.push_back(0.02 + 0.3 * std::pow(k, -p));
      const std::optional<double> order = ObservedOrder(n, costs);
      ASSERT_TRUE(order.has_value()) << "p = " << p;
      EXPECT_NEAR(*order, p, 1e-9) << "p = " << p << ", N1 = " << n[0];
    }
  }
  EXPECT_FALSE(ObservedOrder({8, 16, 32}, {0.03, 0.02, 0.025}).has_value());
  EXPECT_FALSE(ObservedOrder({8, 16, 32}, {0.0278308, 0.0278308, 0.0278308}).has_value());
  EXPECT_THROW(ObservedOrder({8, 16}, {0.1, 0.05}), std::invalid_argument);
  EXPECT_THROW(ObservedOrder({16, 8, 32}, {0.1, 0.2, 0.05}), std::invalid_argument);
}

// A converged result at (V, D) whose answer is `answer` (the quadratic C_inf, with the linear one
// `linear` where given, else the linear C_inf alone), as OptimizeWarnings sees it.
OptimizeResult ResultWithAnswer(double speed, double step, double answer, std::optional<double> linear) {
  OptimizeResult r;
  r.problem = At(speed, step, 32);
  r.status = SolveStatus::kConverged;
  r.trajectory.cost = 1.1 * answer;  // the finest grid, above its limit
  if (linear) {
    r.cost_extrapolated = linear;
    r.cost_extrapolated_quadratic = answer;
  } else {
    r.cost_extrapolated = answer;
  }
  return r;
}

TEST(SolveTest, AWarningSaysWhenTheAnswerLiesBelowTheAnalyticOptimumBeyondItsError) {
  // (0.5, 0.5) walks: the optimum is the collisional walk, C = D V_I^2 / (8 - 2 D^2).
  const double optimum = InvertedPendulumWalk(0.5, 0.5).cost;
  const auto warnings = [](const OptimizeResult& r) { return OptimizeWarnings(r).size(); };
  // Quadratic 1e-3 below with |quadratic - linear| = 2e-3: within its error, no warning; with
  // 0.5e-3, beyond it.
  EXPECT_EQ(warnings(ResultWithAnswer(0.5, 0.5, optimum * (1 - 1e-3), optimum * (1 - 3e-3))), 0u);
  const std::vector<std::string> below =
      OptimizeWarnings(ResultWithAnswer(0.5, 0.5, optimum * (1 - 1e-3), optimum * (1 - 1.5e-3)));
  ASSERT_EQ(below.size(), 1u);
  EXPECT_NE(below[0].find("C_inf (quadratic)"), std::string::npos) << below[0];
  EXPECT_NE(below[0].find("walking"), std::string::npos) << below[0];
  EXPECT_NE(below[0].find("0.001 (relative) below"), std::string::npos) << below[0];
  // A linear C_inf alone has no error estimate: any undershoot beyond rounding warns.
  EXPECT_EQ(warnings(ResultWithAnswer(0.5, 0.5, optimum * (1 - 1e-6), std::nullopt)), 1u);
  EXPECT_EQ(warnings(ResultWithAnswer(0.5, 0.5, optimum * (1 - 1e-10), std::nullopt)), 0u);
  EXPECT_EQ(warnings(ResultWithAnswer(0.5, 0.5, optimum * (1 + 1e-3), std::nullopt)), 0u);
  // The pendular run at (0.8, 1.3): 0.150965 (docs/collisional.md).
  EXPECT_EQ(warnings(ResultWithAnswer(0.8, 1.3, 0.150960, std::nullopt)), 1u);
  EXPECT_EQ(warnings(ResultWithAnswer(0.8, 1.3, 0.150970, std::nullopt)), 0u);
  // Not checked with leg tension allowed, nor for a solve that did not converge.
  OptimizeResult tension = ResultWithAnswer(0.5, 0.5, 0.9 * optimum, std::nullopt);
  tension.problem.force_min = -1;
  EXPECT_EQ(warnings(tension), 0u);
  OptimizeResult failed = ResultWithAnswer(0.5, 0.5, 0.9 * optimum, std::nullopt);
  failed.status = SolveStatus::kFailed;
  EXPECT_EQ(warnings(failed), 0u);
}

TEST(SolveTest, AWarningSaysWhenRefinementStoppedAboveItsTolerance) {
  const double optimum = InvertedPendulumWalk(0.5, 0.5).cost;
  // Estimated error 1e-4 relative, above the answer: no warning without refinement or with a
  // tolerance of 2e-4, one with 5e-5.
  OptimizeResult r = ResultWithAnswer(0.5, 0.5, optimum * (1 + 1e-4), optimum * (1 + 2e-4));
  EXPECT_TRUE(OptimizeWarnings(r).empty());
  r.options.refine_tol = 2e-4;
  EXPECT_TRUE(OptimizeWarnings(r).empty());
  r.options.refine_tol = 5e-5;
  const std::vector<std::string> w = OptimizeWarnings(r);
  ASSERT_EQ(w.size(), 1u);
  EXPECT_NE(w[0].find("above the refinement tolerance 5e-05"), std::string::npos) << w[0];
}

// The one judge of every solver: unterminated or non-finite is failed before any violation is
// looked at; then infeasible above the tolerance; else converged.
TEST(JudgeSolveTest, FailedBeforeInfeasibleBeforeConverged) {
  const double nan = std::nan("");
  EXPECT_EQ(JudgeSolve(false, 0.1, 1.0, 1e-7), SolveStatus::kFailed);
  EXPECT_EQ(JudgeSolve(false, 0.1, 0.0, 1e-7), SolveStatus::kFailed);
  EXPECT_EQ(JudgeSolve(true, nan, 0.0, 1e-7), SolveStatus::kFailed);
  EXPECT_EQ(JudgeSolve(true, 0.1, nan, 1e-7), SolveStatus::kFailed);
  EXPECT_EQ(JudgeSolve(true, 0.1, 2e-7, 1e-7), SolveStatus::kInfeasible);
  EXPECT_EQ(JudgeSolve(true, 0.1, 1e-7, 1e-7), SolveStatus::kConverged);
}

}  // namespace
}  // namespace gaitopt
