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
// `linear` where given, else the linear C_inf alone, equal to C), as OptimizeWarnings sees it: a
// result without its solves, answered from its three numbers.
OptimizeResult ResultWithAnswer(double speed, double step, double answer, std::optional<double> linear) {
  OptimizeResult r;
  r.problem = At(speed, step, 32);
  r.status = SolveStatus::kConverged;
  r.trajectory.cost = 1.1 * answer;  // the finest grid, above its limit
  if (linear) {
    r.cost_extrapolated = linear;
    r.cost_extrapolated_quadratic = answer;
  } else {
    // A linear C_inf alone carries the whole extrapolation C - C_inf as its error: none here.
    r.trajectory.cost = answer;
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
  // A linear C_inf equal to C has no error: any undershoot beyond rounding warns.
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

// The rules of docs/optimizing.md, "The answer and its error", on synthetic series.
AnswerInputs Series(const std::vector<double>& n, const std::vector<double>& c) {
  AnswerInputs in;
  in.sizes = n;
  in.costs = c;
  in.finest_cost = c.back();
  return in;
}

bool Mentions(const CostAnswer& a, const std::string& words) {
  for (const std::string& s : a.fallbacks) {
    if (s.find(words) != std::string::npos) return true;
  }
  return false;
}

TEST(AnswerTest, OneGridIsTooCoarseToExtrapolate) {
  const CostAnswer a = AnswerFromSeries(Series({8}, {0.0227}));
  EXPECT_EQ(a.value, 0.0227);
  EXPECT_STREQ(a.source, "C (finest grid)");
  EXPECT_FALSE(a.estimated_error.has_value());
  ASSERT_EQ(a.fallbacks.size(), 1u);
  EXPECT_NE(a.fallbacks[0].find("grid too coarse to extrapolate"), std::string::npos) << a.fallbacks[0];
  EXPECT_NE(a.fallbacks[0].find("--knots"), std::string::npos) << a.fallbacks[0];
}

TEST(AnswerTest, TwoGridsGiveTheLinearLimitWithTheWholeCorrectionAsItsError) {
  // C = 0.02 + 0.3/N: the linear C_inf is exact; its error is the whole extrapolation C(16) - 0.02.
  const CostAnswer a = AnswerFromSeries(Series({8, 16}, {0.02 + 0.3 / 8, 0.02 + 0.3 / 16}));
  EXPECT_STREQ(a.source, "C_inf (linear)");
  EXPECT_NEAR(a.value, 0.02, 1e-15);
  ASSERT_TRUE(a.estimated_error.has_value());
  EXPECT_NEAR(*a.estimated_error, 0.3 / 16, 1e-15);
  EXPECT_TRUE(Mentions(a, "only two grids converged")) << a.fallbacks.size();
  // Rising: no extrapolation; the finest C with the rise as its error.
  const CostAnswer up = AnswerFromSeries(Series({8, 16}, {0.030, 0.031}));
  EXPECT_STREQ(up.source, "C (finest grid)");
  EXPECT_EQ(up.value, 0.031);
  EXPECT_NEAR(*up.estimated_error, 0.001, 1e-15);
  EXPECT_TRUE(Mentions(up, "not monotone"));
}

TEST(AnswerTest, AMonotoneFirstOrderSeriesGivesTheQuadraticLimit) {
  std::vector<double> c;
  for (double n : {8.0, 16.0, 32.0}) c.push_back(0.02 + 0.3 / n - 0.7 / (n * n));
  const CostAnswer a = AnswerFromSeries(Series({8, 16, 32}, c));
  EXPECT_STREQ(a.source, "C_inf (quadratic)");
  EXPECT_NEAR(a.value, 0.02, 1e-14);
  EXPECT_TRUE(a.fallbacks.empty());
  const double linear = ExtrapolateCost({8, 16, 32}, c, 1);
  // At least |Q - L| and the stated fraction of the whole extrapolation C(32) - Q.
  EXPECT_GE(*a.estimated_error, std::abs(a.value - linear));
  EXPECT_GE(*a.estimated_error, 5e-3 * (c.back() - a.value) * (1 - 1e-12));
  EXPECT_NEAR(*a.estimated_error, std::max(std::abs(a.value - linear), 5e-3 * (c.back() - a.value)), 1e-15);
  // On the paper's even grid, a larger part of the extrapolation.
  AnswerInputs even = Series({8, 16, 32}, c);
  even.even_grid = true;
  EXPECT_NEAR(*AnswerFromSeries(even).estimated_error,
              std::max(std::abs(a.value - linear), 5e-2 * (c.back() - a.value)), 1e-15);
}

// A basin found late (its series begins after the coarsest grid): three grids and no coarser one
// to check the fit, so the whole extrapolation C(256) - Q is the error, and a sentence says why.
TEST(AnswerTest, ALateBasinsThreeGridsHaveTheWholeExtrapolationAsTheirError) {
  std::vector<double> c;
  for (double n : {64.0, 128.0, 256.0}) c.push_back(0.08 + 0.3 / n - 0.7 / (n * n));
  AnswerInputs in = Series({64, 128, 256}, c);
  in.knots = {64, 128, 256};
  const double plain = *AnswerFromSeries(in).estimated_error;
  in.late_series = true;
  const CostAnswer a = AnswerFromSeries(in);
  ASSERT_STREQ(a.source, "C_inf (quadratic)");
  EXPECT_NEAR(*a.estimated_error, c.back() - a.value, 1e-15);
  EXPECT_GT(*a.estimated_error, 10 * plain);
  EXPECT_TRUE(Mentions(a, "the basin was found first on N = 64, so only N = 64, 128, 256 converged"));
  // A fourth grid checks the fit as for any series.
  c.push_back(0.08 + 0.3 / 512 - 0.7 / (512.0 * 512));
  AnswerInputs four = Series({64, 128, 256, 512}, c);
  four.late_series = true;
  EXPECT_TRUE(AnswerFromSeries(four).fallbacks.empty());
}

TEST(AnswerTest, AFourthGridAddsTheChangeOfTheQuadraticLimit) {
  // A cubic term: the quadratic C_inf of 8, 16, 32 and of 16, 32, 64 differ; the error covers it.
  const std::vector<double> n = {8, 16, 32, 64};
  std::vector<double> c;
  for (double k : n) c.push_back(0.02 + 0.3 / k + 0.5 / (k * k) + 40.0 / (k * k * k));
  const CostAnswer a = AnswerFromSeries(Series(n, c));
  ASSERT_STREQ(a.source, "C_inf (quadratic)");
  const double previous = ExtrapolateCost({8, 16, 32}, {c[0], c[1], c[2]}, 2);
  EXPECT_GE(*a.estimated_error, std::abs(a.value - previous));
  EXPECT_GE(*a.estimated_error, std::abs(a.value - 0.02));  // and it bounds the true error here
  const double linear = ExtrapolateCost(n, c, 1);
  EXPECT_NEAR(
      *a.estimated_error,
      std::max({std::abs(a.value - linear), std::abs(a.value - previous), 5e-3 * (c.back() - a.value)}),
      1e-15);
}

TEST(AnswerTest, ATurnedSeriesFallsBackToTheFinestCost) {
  // The issue's own series at (0.8, 1.2): C(32), C(64), C(128) turn.
  const CostAnswer a = AnswerFromSeries(Series({32, 64, 128}, {0.139465, 0.139313, 0.139347}));
  EXPECT_STREQ(a.source, "C (finest grid)");
  EXPECT_EQ(a.value, 0.139347);
  // Its excess over the cheapest grid plus the largest step: 3.4e-5 + 1.52e-4, which covers the
  // analytic optimum's 0.139174 (1.73e-4 below).
  EXPECT_NEAR(*a.estimated_error, (0.139347 - 0.139313) + (0.139465 - 0.139313), 1e-15);
  EXPECT_GE(*a.estimated_error, 0.139347 - 0.139174);
  ASSERT_EQ(a.fallbacks.size(), 1u);
  EXPECT_NE(a.fallbacks[0].find("not monotone on N = 32, 64, 128"), std::string::npos) << a.fallbacks[0];
  // Never above the finest C, nor anywhere a turned series leaves its finest grid.
  EXPECT_LE(a.value, 0.139347);
}

TEST(AnswerTest, AFlatSeriesIsItsFinestCostWithItsSpread) {
  const CostAnswer a = AnswerFromSeries(Series({8, 16, 32}, {0.0278308, 0.0278308, 0.0278308 * (1 + 1e-10)}));
  EXPECT_STREQ(a.source, "C (finest grid)");
  EXPECT_TRUE(a.fallbacks.empty());
  EXPECT_NEAR(*a.estimated_error, 0.0278308 * 1e-10, 1e-18);
  // Flat from the second finest grid on (uphill at the slope's lower bound): the same, no warning.
  const CostAnswer b = AnswerFromSeries(Series({8, 16, 32}, {0.099834, 0.099833, 0.099833}));
  EXPECT_STREQ(b.source, "C (finest grid)");
  EXPECT_TRUE(b.fallbacks.empty());
  EXPECT_NEAR(*b.estimated_error, 1e-6, 1e-15);
}

TEST(AnswerTest, AnOrderOutOfRangeFallsBackToTheLinearLimit) {
  // p = 0.3: slower than the 1/N the fits assume.
  const std::vector<double> n = {8, 16, 32};
  std::vector<double> slow;
  for (double k : n) slow.push_back(0.02 + 0.3 * std::pow(k, -0.3));
  const CostAnswer a = AnswerFromSeries(Series(n, slow));
  EXPECT_STREQ(a.source, "C_inf (linear)");
  EXPECT_NEAR(a.value, ExtrapolateCost(n, slow, 1), 1e-15);
  EXPECT_GE(*a.estimated_error, slow.back() - a.value);
  EXPECT_TRUE(Mentions(a, "outside [0.5, 2]"));
  // p = 2.2: the quadratic fit stays below C(32); the linear one is used, the order named.
  std::vector<double> fast;
  for (double k : n) fast.push_back(0.02 + 0.3 * std::pow(k, -2.2));
  const CostAnswer b = AnswerFromSeries(Series(n, fast));
  EXPECT_STREQ(b.source, "C_inf (linear)");
  EXPECT_TRUE(Mentions(b, "is 2.2, outside [0.5, 2]"));
}

TEST(AnswerTest, AnExtrapolationAboveTheFinestCostFallsBackToIt) {
  // p = 3 on doubling grids: (C1 - C2) / (C2 - C3) = 8 > 5, so the quadratic fit rises above C(32).
  const std::vector<double> n = {8, 16, 32};
  std::vector<double> c;
  for (double k : n) c.push_back(0.02 + 0.3 * std::pow(k, -3));
  ASSERT_GT(ExtrapolateCost(n, c, 2), c.back());
  const CostAnswer a = AnswerFromSeries(Series(n, c));
  EXPECT_STREQ(a.source, "C (finest grid)");
  EXPECT_EQ(a.value, c.back());
  EXPECT_NEAR(*a.estimated_error, ExtrapolateCost(n, c, 2) - c.back(), 1e-15);
  EXPECT_TRUE(Mentions(a, "lies above the finest grid's C"));
}

TEST(AnswerTest, AnActiveBoundIsNamedAndItsEffectAddedToTheError) {
  std::vector<double> c;
  for (double k : {8.0, 16.0, 32.0}) c.push_back(0.02 + 0.3 / k - 0.7 / (k * k));
  AnswerInputs in = Series({8, 16, 32}, c);
  const double plain = *AnswerFromSeries(in).estimated_error;
  in.force_bound = AnswerInputs::ActiveBound{"--force-max", 3, 3, BoundEffect{3, 6, 0.004, true}};
  const CostAnswer a = AnswerFromSeries(in);
  EXPECT_NEAR(*a.estimated_error, plain + 0.004, 1e-15);
  ASSERT_EQ(a.fallbacks.size(), 1u);
  EXPECT_NE(a.fallbacks[0].find("force bound (--force-max 3, peak force 3)"), std::string::npos)
      << a.fallbacks[0];
  EXPECT_NE(a.fallbacks[0].find("added to the answer's estimated error"), std::string::npos)
      << a.fallbacks[0];
  // Without an estimate of its effect: said so, nothing added.
  in.force_bound->effect.reset();
  in.stance_bound = AnswerInputs::ActiveBound{"--min-stance", 0.001, 0.001, std::nullopt};
  const CostAnswer b = AnswerFromSeries(in);
  EXPECT_NEAR(*b.estimated_error, plain, 1e-15);
  ASSERT_EQ(b.fallbacks.size(), 2u);
  EXPECT_NE(b.fallbacks[0].find("not estimated"), std::string::npos) << b.fallbacks[0];
  EXPECT_NE(b.fallbacks[1].find("stance bound (--min-stance 0.001"), std::string::npos) << b.fallbacks[1];
}

TEST(AnswerTest, TheBoundsAreReadOffTheReportedGait) {
  OptimizeResult r;
  r.problem = At(0.5, 0.5, 8);
  r.status = SolveStatus::kConverged;
  r.problem.force_max = 2;
  r.features.peak_force = 2 * (1 - 2e-6);  // IPOPT's interior point, just inside
  r.trajectory.stance_time = r.problem.min_stance + 1e-10;
  EXPECT_TRUE(ForceBoundActive(r));
  EXPECT_TRUE(StanceBoundActive(r));
  r.features.peak_force = 2 * (1 - 1e-4);
  r.trajectory.stance_time = r.problem.min_stance + 1e-7;  // 1e-4 of epsilon: off it
  EXPECT_FALSE(ForceBoundActive(r));
  EXPECT_FALSE(StanceBoundActive(r));
}

TEST(AnswerTest, OptimizeStoresOneAnswerEveryOutputReads) {
  // A real solve: the answer of its series, the same through AnswerCost and DecideAnswer.
  SolveOptions o;
  o.intervals = {8, 16, 32};
  o.starts = 1;
  o.refine_tol = 0;
  OptimizeResult r = Optimize(At(0.5, 0.5), o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  const CostAnswer before = AnswerCost(r);
  DecideAnswer(r);
  ASSERT_TRUE(r.answer.has_value());
  EXPECT_EQ(r.answer->value, before.value);
  EXPECT_STREQ(r.answer->source, before.source);
  EXPECT_EQ(AnswerCost(r).value, before.value);
  EXPECT_EQ(AnswerCostWeighted(r).value, before.value);  // unweighted: C_w = C
  EXPECT_TRUE(before.estimated_error.has_value());
  // Grids out of order or repeated are refused, not sorted.
  const auto optimize_on = [&](std::vector<int> grids) {
    SolveOptions bad = o;
    bad.intervals = std::move(grids);
    return Optimize(At(0.5, 0.5), bad);
  };
  EXPECT_THROW(optimize_on({16, 8}), std::invalid_argument);
  EXPECT_THROW(optimize_on({8, 8}), std::invalid_argument);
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
