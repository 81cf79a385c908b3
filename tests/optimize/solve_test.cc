// The optimiser discovers the paper's three gaits, and its costs converge to the analytic ones.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <memory>
#include <thread>
#include <tuple>

#include "analytic/collisional.h"
#include "optimize/optimize.h"
#include "transcription/single_shooting.h"
#include "model/trajectory.h"

namespace gaitopt {
namespace {

// The problem at (V, D) on N intervals, other settings at their defaults.
GaitProblem At(double speed, double step, int intervals = GaitProblem{}.intervals) {
  GaitProblem p;
  p.speed = speed;
  p.step_length = step;
  p.intervals = intervals;
  return p;
}

OptimizeResult Solve(double speed, double step) {
  SolveOptions o;  // N = 8, 16, 32; 4 starts per grid, seed 1
  return Optimize(At(speed, step), o);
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
  // The README's table ("Convergence", even grid, 8, 16, 32), to its printed digits.
  EXPECT_NEAR(*r.cost_extrapolated_quadratic, 0.019907, 1e-6);
  EXPECT_NEAR(*r.cost_extrapolated, 0.019893, 1e-6);
  // Finite N costs approach from above, on the 1/N asymptote: no grid needed the consistency pass.
  EXPECT_GT(r.trajectory.cost, analytic);
  ASSERT_TRUE(r.observed_order.has_value());
  EXPECT_NEAR(*r.observed_order, 1.0, 0.1);
  for (const SolveRecord& s : r.solves) EXPECT_NE(s.start, StartKind::kFinest);
}

TEST(SolveTest, TheEndRefinedGridExtrapolatesAShortWalkTenTimesCloser) {
  // The end refinement (T11) resolves the heel strike and the push-off: at (0.5, 0.4), N = 8, 16,
  // 32, m = 2, the quadratic C_inf is 3.4e-5 from the collisional walk (3.5e-4 on the even grid)
  // and the linear one 1.4e-4 (7.1e-4), with the finest C 2.8 % above it (10 %).
  GaitProblem p = At(0.5, 0.4);
  p.end_refinement = 2;
  const OptimizeResult r = Optimize(p, SolveOptions{});
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.features.label, GaitLabel::kWalking);
  const double analytic = InvertedPendulumWalk(0.5, 0.4).cost;
  ASSERT_TRUE(r.cost_extrapolated_quadratic && r.cost_extrapolated);
  EXPECT_NEAR(*r.cost_extrapolated_quadratic / analytic, 1.0, 1e-4);
  EXPECT_NEAR(*r.cost_extrapolated / analytic, 1.0, 3e-4);
  EXPECT_GT(r.trajectory.cost, analytic);
  EXPECT_LT(r.trajectory.cost / analytic, 1.04);
  ASSERT_TRUE(r.observed_order.has_value());
  EXPECT_NEAR(*r.observed_order, 1.0, 0.1);
}

TEST(SolveTest, TheSlowLongStepCornerStaysOnOneBranchAcrossGrids) {
  // At (0.1, 1.587), with the map's options (seeded starts on N = 8 only), a single-shooting warm
  // start once left N = 16 in a dearer local optimum (C = 0.2955 between C(8) = 0.2966 and
  // C(32) = 0.1908), and the fit through it gave C_inf = 0.017 against the analytic 0.160. The
  // N = 8 optimum came through multiple shooting, so the warm start now goes there first and finds
  // the finest's branch, C(16) = 0.2281 (docs/transcription.md, "Multiple shooting").
  GaitProblem p = At(0.1, 1.5869565217391304);
  SolveOptions o;
  o.starts = 3;
  o.starts_on_every_grid = false;
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  std::vector<double> costs;
  for (int best : r.best_per_grid) {
    ASSERT_GE(best, 0);
    costs.push_back(r.solves[best].cost);
  }
  EXPECT_NEAR(costs[1], 0.2281, 1e-3);
  EXPECT_GT(costs[0] - costs[1], 0.25 * (costs[0] - costs[2]));  // a 1/N series falls by 2/3 of it
  ASSERT_TRUE(r.observed_order.has_value());
  EXPECT_NEAR(*r.observed_order, 1.0, 0.5);
  const double analytic = OptimalPendularRun(p.speed, p.step_length).cost;
  EXPECT_NEAR(*r.cost_extrapolated_quadratic / analytic, 1.0, 0.1);  // not asymptotic at V = 0.1
}

OptimizeResult SolveLikeTheMap(double speed, double step, double refine_tol) {
  GaitProblem p = At(speed, step);
  SolveOptions o;
  o.starts = 3;
  o.starts_on_every_grid = false;
  o.refine_tol = refine_tol;
  return Optimize(p, o);
}

TEST(SolveTest, RefinementAddsAGridWhereTheTwoFitsDisagreeAndMeetsTheAnalyticCost) {
  // (0.348, 0.804), walking: through N = 8, 16, 32 the linear and quadratic C_inf differ by 3.4e-3
  // and the quadratic is 1.1e-3 low; with N = 64 added it is within 1.1e-4 (docs/transcription.md, T9).
  const double speed = 0.34782608695652173, step = 0.80434782608695654;
  const double analytic = InvertedPendulumWalk(speed, step).cost;
  const OptimizeResult plain = SolveLikeTheMap(speed, step, 0);
  const OptimizeResult refined = SolveLikeTheMap(speed, step, 2.5e-4);
  ASSERT_EQ(plain.status, SolveStatus::kConverged);
  ASSERT_EQ(refined.status, SolveStatus::kConverged);
  EXPECT_EQ(plain.options.intervals, (std::vector<int>{8, 16, 32}));
  EXPECT_EQ(refined.options.intervals, (std::vector<int>{8, 16, 32, 64}));
  EXPECT_EQ(refined.problem.intervals, 64);
  EXPECT_EQ(refined.best_per_grid.size(), 4u);
  EXPECT_GT(std::abs(*plain.cost_extrapolated_quadratic / analytic - 1), 1e-3);
  EXPECT_NEAR(*refined.cost_extrapolated_quadratic / analytic, 1.0, 3e-4);
  // The grids it shares with the plain solve are the same solves.
  for (size_t g = 0; g < 3; ++g) {
    EXPECT_EQ(refined.solves[refined.best_per_grid[g]].cost, plain.solves[plain.best_per_grid[g]].cost);
  }
}

TEST(SolveTest, RefinementAddsAGridWhereTheFitsAgreeBelowTheCollisionalBound) {
  // (0.265, 0.257), walking: C(8), C(16), C(32) have observed order 1.00005, so the two fits agree
  // to 2.8e-6 and T9's first two conditions are met, yet both lie 2.3e-4 below the collisional walk,
  // which bounds the limit from below. Refinement goes on; with N = 64 the quadratic C_inf is
  // within 1.2e-5 (docs/transcription.md, T9).
  const double speed = 0.26521739130434785, step = 0.25652173913043480;
  const double analytic = InvertedPendulumWalk(speed, step).cost;
  const auto solve = [&](double refine_tol) {
    GaitProblem p = At(speed, step);
    p.end_refinement = 2;  // the map's grid
    SolveOptions o;
    o.starts = 3;
    o.starts_on_every_grid = false;
    o.refine_tol = refine_tol;
    return Optimize(p, o);
  };
  const OptimizeResult three = solve(0);
  ASSERT_EQ(three.status, SolveStatus::kConverged);
  const double linear = *three.cost_extrapolated, quadratic = *three.cost_extrapolated_quadratic;
  ASSERT_LT(std::abs(quadratic - linear), 2.5e-5 * quadratic);
  ASSERT_LT(quadratic, (1 - 2e-4) * analytic);
  const OptimizeResult refined = solve(2.5e-5);
  ASSERT_EQ(refined.status, SolveStatus::kConverged);
  EXPECT_EQ(refined.options.intervals, (std::vector<int>{8, 16, 32, 64}));
  EXPECT_NEAR(*refined.cost_extrapolated_quadratic / analytic, 1.0, 3e-5);
}
TEST(SolveTest, ACoarseGridLeftOnADearerBranchIsSolvedAgainFromTheFinest) {
  // (0.93, 1.59), pendular running, with the map's options: the warm start leaves N = 16 at the
  // N = 8 cost (0.187450), above the finest's branch; the observed order of 16, 32, 64 is 2.6 and
  // the quadratic C_inf +3.9e-3 high. Solved again from the finest solution, N = 16 finds 0.185291
  // and C_inf is within 1e-5. Should the warm start alone ever find that branch here, this test
  // needs another such cell.
  const double speed = 0.92608695652173911, step = 1.5869565217391304;
  const OptimizeResult r = SolveLikeTheMap(speed, step, 2.5e-4);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_TRUE(std::any_of(r.solves.begin(), r.solves.end(),
                          [](const SolveRecord& s) { return s.start == StartKind::kFinest; }));
  ASSERT_EQ(r.best_per_grid.size(), 4u);
  const SolveRecord& sixteen = r.solves[r.best_per_grid[1]];
  EXPECT_EQ(sixteen.start, StartKind::kFinest);
  EXPECT_NEAR(sixteen.cost, 0.185291, 1e-5);
  ASSERT_TRUE(r.observed_order.has_value());
  EXPECT_NEAR(*r.observed_order, 1.0, 0.2);
  EXPECT_NEAR(*r.cost_extrapolated_quadratic / OptimalPendularRun(speed, step).cost, 1.0, 1e-4);
}

TEST(SolveTest, RefinementStopsAtTheFinestGridAllowed) {
  GaitProblem p = At(0.34782608695652173, 0.80434782608695654);
  SolveOptions o;
  o.starts = 1;
  o.starts_on_every_grid = false;
  o.intervals = {4, 8, 16};
  o.refine_tol = 1e-12;  // never met
  o.max_intervals = 32;
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.options.intervals, (std::vector<int>{4, 8, 16, 32}));
}

TEST(SolveTest, EquilibratedForcesReachTheSameOptimum) {
  // The scaling of the force variables (T10) changes SLSQP's path, not the problem: from the same
  // warm start both end at the same optimum.
  GaitProblem p = At(0.7, 1.0, 16);
  SolveOptions o;
  const SolveRecord coarse = SolveFrom(p, PendularStart(p).z, o);
  ASSERT_EQ(coarse.status, SolveStatus::kConverged);
  GaitProblem fine = p;
  fine.intervals = 32;
  const Eigen::VectorXd start = ResampleDecision(coarse.z, fine);
  const SolveRecord plain = SolveFrom(fine, start, o);
  o.equilibrate_forces = true;
  const SolveRecord scaled = SolveFrom(fine, start, o);
  ASSERT_EQ(plain.status, SolveStatus::kConverged);
  ASSERT_EQ(scaled.status, SolveStatus::kConverged);
  // SLSQP's ftol stop bounds the last step, not the distance to the optimum: 2.4e-7 apart here.
  EXPECT_NEAR(scaled.cost / plain.cost, 1.0, 1e-6);
  EXPECT_LT(scaled.max_violation, 1e-9);
  EXPECT_NEAR((scaled.z - plain.z).lpNorm<Eigen::Infinity>(), 0.0, 1e-3 * plain.z.lpNorm<Eigen::Infinity>());
}

TEST(SolveTest, AStartFromAGaitJudgedOnItsSegmentStartsKeepsThatThroughResampling) {
  GaitProblem p = At(0.5, 0.5, 8);
  const StartPoint arc = WalkingStart(p);
  EXPECT_FALSE(SolvedStart(p, arc.z).single_shot_misses);
  const StartPoint judged = SolvedStart(p, arc.z, {arc.knot_states[4]});
  GaitProblem fine = p;
  fine.intervals = 16;
  EXPECT_TRUE(judged.single_shot_misses);
  EXPECT_TRUE(ResampleStart(judged, fine).single_shot_misses);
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
  // The README's table ("Convergence", even grid, 8, 16, 32): linear 0.104306 (-6.3e-4), quadratic
  // 0.104389 (+1.6e-4) against the pendular optimum 0.104372.
  ASSERT_TRUE(r.cost_extrapolated_quadratic.has_value());
  EXPECT_NEAR(*r.cost_extrapolated_quadratic, 0.104389, 1e-6);
  EXPECT_NEAR(*r.cost_extrapolated, 0.104306, 1e-6);
  const double optimum = OptimalPendularRun(0.7, 1.0).cost;
  EXPECT_NEAR(*r.cost_extrapolated_quadratic / optimum - 1, 1.6e-4, 1e-5);
}

TEST(SolveTest, TheEndRefinedPendularRunExtrapolatesToTheOptimumAsTheReadmeSays) {
  // README "Convergence", the default end-refined grid (m = 2), 8, 16, 32, 4 starts: linear
  // 0.1043709 (-1.3e-5), quadratic 0.1043735 (+1.1e-5) against the pendular optimum 0.104372, ten
  // times closer than on the even grid (the walk's end-refined numbers: cli.map_tiny_with_figures).
  GaitProblem p = At(0.7, 1.0);
  p.end_refinement = 2;
  const OptimizeResult r = Optimize(p, SolveOptions{});
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.features.label, GaitLabel::kPendularRunning);
  ASSERT_TRUE(r.cost_extrapolated_quadratic && r.cost_extrapolated);
  EXPECT_NEAR(*r.cost_extrapolated_quadratic, 0.1043735, 1e-7);
  EXPECT_NEAR(*r.cost_extrapolated, 0.1043709, 1e-7);
  const double optimum = OptimalPendularRun(0.7, 1.0).cost;
  EXPECT_NEAR(*r.cost_extrapolated_quadratic / optimum - 1, 1.1e-5, 2e-6);
  EXPECT_NEAR(*r.cost_extrapolated / optimum - 1, -1.3e-5, 2e-6);
  EXPECT_GT(r.trajectory.cost, optimum);
}

// Optimize tells an external solver (SolveOptions::solver, IPOPT's hook) which starts are solved
// gaits of another grid (warm and finest starts: IPOPT then keeps tau_s on its active bound) and
// which are guesses. A spy solver, SLSQP's own solve, notes the flag it was called with in
// solver_result, which Optimize keeps.
// SolveOptions::stop: set before the call, Optimize throws Interrupted before any solve; set by
// another thread during a solve of several seconds, SLSQP's next evaluation ends it and Optimize
// throws Interrupted rather than returning the solves made so far.
TEST(SolveTest, TheStopFlagAbandonsOptimizeWithInterrupted) {
  GaitProblem p;
  p.speed = 0.3;
  p.step_length = 1.5;
  SolveOptions o;
  o.intervals = {8, 16, 32, 64};
  std::atomic<bool> stop{true};
  o.stop = &stop;
  EXPECT_THROW(Optimize(p, o), Interrupted);
  stop = false;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  EXPECT_THROW(Optimize(p, o), Interrupted);
  stopper.join();
}

// An external solver that stops the work in its first solve (as IPOPT's iteration callback does):
// no further solve is made.
TEST(SolveTest, AnExternalSolverStoppedMidSolveEndsOptimize) {
  std::atomic<bool> stop{false};
  int calls = 0;
  auto stopping = std::make_shared<ExternalSolver>();
  stopping->name = "stopping";
  stopping->solve = [&](const GaitProblem& problem, const StartPoint& start, bool,
                        const SolveOptions& options) {
    ++calls;
    SolveOptions slsqp = options;
    slsqp.solver = nullptr;
    slsqp.stop = nullptr;
    SolveRecord r = SolveFrom(problem, start.z, slsqp);
    stop = true;
    return r;
  };
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.5;
  SolveOptions o;
  o.intervals = {8, 16};
  o.starts = 3;
  o.solver = stopping;
  o.stop = &stop;
  EXPECT_THROW(Optimize(p, o), Interrupted);
  EXPECT_EQ(calls, 1);
}

TEST(SolveTest, AnExternalSolverIsToldWhichStartsAreSolvedGaits) {
  auto spy = std::make_shared<ExternalSolver>();
  spy->name = "spy";
  spy->solve = [](const GaitProblem& problem, const StartPoint& start, bool from_solved_gait,
                  const SolveOptions& options) {
    SolveOptions slsqp = options;
    slsqp.solver = nullptr;
    SolveRecord r = SolveFrom(problem, start.z, slsqp);
    r.solver = "spy";
    r.solver_result = from_solved_gait ? "solved gait" : "guess";
    return r;
  };
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.5;
  p.intervals = 16;
  SolveOptions o;
  o.intervals = {8, 16};
  o.starts = 2;
  o.solver = spy;
  const OptimizeResult r = Optimize(p, o);
  int solved_gaits = 0, guesses = 0;
  for (const SolveRecord& s : r.solves) {
    ASSERT_EQ(s.solver, "spy");
    const bool solved_gait = s.start == StartKind::kWarm || s.start == StartKind::kFinest;
    EXPECT_EQ(s.solver_result, solved_gait ? "solved gait" : "guess")
        << StartKindName(s.start) << " start, N = " << s.intervals;
    ++(solved_gait ? solved_gaits : guesses);
  }
  EXPECT_GT(solved_gaits, 0);
  EXPECT_GT(guesses, 0);
}

TEST(SolveTest, OnASlopeTheNetLegWorkPerStepIsDSinG) {
  // A periodic gait returns to its state one step D further along the ground, raised by D sin G:
  // W+ + W- = D sin G (docs/collisional.md, S1), to the feasibility tolerance 1e-7 of the
  // periodicity. Uphill costs more positive work than level ground, downhill less.
  double level = 0;
  for (const double slope : {0.0, 0.1, -0.1}) {
    GaitProblem p = At(0.5, 0.5);
    p.slope = slope;
    p.end_refinement = 2;
    SolveOptions o;
    o.intervals = {8, 16};
    const OptimizeResult r = Optimize(p, o);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "G = " << slope;
    const GaitTrajectory& t = r.trajectory;
    EXPECT_NEAR(t.positive_work + t.negative_work, p.step_length * std::sin(slope), 1e-6) << "G = " << slope;
    // S2b, to the same tolerance: uphill at (0.5, 0.5) the optimum reaches the bound (no negative work).
    EXPECT_GE(t.positive_work, p.step_length * std::max(0.0, std::sin(slope)) - 1e-6) << "G = " << slope;
    if (slope == 0) {
      level = r.trajectory.cost;
    } else if (slope > 0) {
      EXPECT_GT(r.trajectory.cost, level);
    } else {
      EXPECT_LT(r.trajectory.cost, level);
    }
  }
}

TEST(SolveTest, UphillIsDownhillRunBackwards) {
  // Time reversal, mirrored, maps every gait at G onto one at -G with W+ and |W-| exchanged
  // (docs/collisional.md, S2e): C*(G) = C*(-G) + sin G. At (0.5, 0.5), G = +-0.03, neither side
  // passive, the optimiser's extrapolated costs obey it to their own accuracy (the smoothing makes
  // the transcription at finite N not quite time-symmetric: compare C_inf).
  const double slope = 0.03;
  double c[2];
  for (int side = 0; side < 2; ++side) {
    GaitProblem p = At(0.5, 0.5);
    p.slope = side == 0 ? slope : -slope;
    p.end_refinement = 2;
    SolveOptions o;
    o.intervals = {8, 16, 32};
    const OptimizeResult r = Optimize(p, o);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "G = " << p.slope;
    ASSERT_TRUE(r.cost_extrapolated_quadratic.has_value());
    c[side] = *r.cost_extrapolated_quadratic;
  }
  ASSERT_GT(c[1], 1e-3);  // downhill still needs positive work here: not a passive walk
  EXPECT_NEAR(c[0] - c[1], std::sin(slope), 1e-6) << c[0] << " " << c[1];  // measured 7.7e-9
}

TEST(SolveTest, MuscleWorkWeightsChangeTheCostButNotTheGait) {
  // C_w = (B1 + B2) C - B2 sin G on every periodic gait (docs/collisional.md, S2c), so the weighted
  // objective has the paper's optimum. With Margaria's weights (4, 1/1.2) at (0.5, 0.5), G = 0.03,
  // the optimiser minimising C_w lands on the gait that minimises C: C equal to 1e-7 (relative;
  // the solver's tolerance), forces to 1e-4 of the peak; and its C_w and C_w's fits obey S2c.
  GaitProblem p = At(0.5, 0.5);
  p.slope = 0.03;
  p.end_refinement = 2;
  SolveOptions o;
  o.intervals = {8, 16, 32};
  const OptimizeResult plain = Optimize(p, o);
  p.positive_work_weight = 4;
  p.negative_work_weight = 1 / 1.2;
  const OptimizeResult weighted = Optimize(p, o);
  ASSERT_EQ(plain.status, SolveStatus::kConverged);
  ASSERT_EQ(weighted.status, SolveStatus::kConverged);
  EXPECT_NEAR(weighted.trajectory.cost / plain.trajectory.cost, 1.0, 1e-7);
  EXPECT_NEAR(*weighted.cost_extrapolated_quadratic / *plain.cost_extrapolated_quadratic, 1.0, 1e-7);
  ASSERT_EQ(weighted.trajectory.leg_force.size(), plain.trajectory.leg_force.size());
  const double peak = *std::max_element(plain.trajectory.leg_force.begin(), plain.trajectory.leg_force.end());
  for (size_t k = 0; k < plain.trajectory.leg_force.size(); ++k)
    EXPECT_NEAR(weighted.trajectory.leg_force[k], plain.trajectory.leg_force[k], 1e-4 * peak) << "knot " << k;
  const double b = 4 + 1 / 1.2, sin_g = std::sin(0.03);
  EXPECT_NEAR(weighted.trajectory.cost_weighted, b * weighted.trajectory.cost - sin_g / 1.2, 1e-7);
  EXPECT_NEAR(*weighted.cost_weighted_extrapolated_quadratic,
              b * *weighted.cost_extrapolated_quadratic - sin_g / 1.2, 1e-7);
  // At the paper's weights C_w is C, and its fits C's.
  EXPECT_EQ(plain.trajectory.cost_weighted, plain.trajectory.cost);
  EXPECT_EQ(plain.cost_weighted_extrapolated_quadratic, plain.cost_extrapolated_quadratic);
}

OptimizeResult SolveOnASlope(double speed, double step, double slope) {
  GaitProblem p = At(speed, step);
  p.slope = slope;
  p.end_refinement = 2;
  return Optimize(p, SolveOptions{});
}

TEST(SolveTest, OnASlopeWalksAndRunsExtrapolateToTheirCollisionalGaits) {
  // C_inf (quadratic, N = 8, 16, 32) against the slope's collisional walk (S3-S10) uphill and
  // downhill, within 1e-3 as on level ground (measured -5.8e-6, -1.6e-5, +1.7e-4); the impulsive
  // runs within 1 %, the bias of the stance held at epsilon = 1e-3 (measured +0.07 %, +0.34 %).
  for (const auto& [speed, step, slope] :
       {std::tuple{0.5, 0.5, 0.03}, std::tuple{0.6, 0.5, -0.03}, std::tuple{0.4, 0.6, 0.05}}) {
    const OptimizeResult r = SolveOnASlope(speed, step, slope);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "G = " << slope;
    EXPECT_EQ(r.features.label, GaitLabel::kWalking) << "G = " << slope;
    const SlopeWalk walk = InvertedPendulumWalkOnSlope(speed, step, slope);
    ASSERT_TRUE(walk.feasible);
    EXPECT_NEAR(*r.cost_extrapolated_quadratic / walk.cost, 1.0, 1e-3)
        << "V = " << speed << ", G = " << slope;
  }
  // Pendular running uphill and downhill against the slope's family optimum (S16; measured
  // -4.3e-5 downhill).
  for (const double slope : {0.05, -0.05}) {
    const OptimizeResult r = SolveOnASlope(0.7, 1.0, slope);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "G = " << slope;
    EXPECT_EQ(r.features.label, GaitLabel::kPendularRunning) << "G = " << slope;
    const SlopeCollisionalGaits gaits = CollisionalOnSlope(0.7, 1.0, slope);
    ASSERT_EQ(gaits.optimal, GaitLabel::kPendularRunning);
    EXPECT_NEAR(*r.cost_extrapolated_quadratic / gaits.optimal_cost, 1.0, 1e-3) << "G = " << slope;
  }
  for (const double slope : {0.05, -0.05}) {
    const OptimizeResult r = SolveOnASlope(1.5, 0.5, slope);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "G = " << slope;
    EXPECT_EQ(r.features.label, GaitLabel::kImpulsiveRunning) << "G = " << slope;
    EXPECT_NEAR(*r.cost_extrapolated_quadratic / ImpulsiveRunOnSlope(1.5, 0.5, slope).cost, 1.0, 1e-2)
        << "G = " << slope;
  }
}

TEST(SolveTest, DownhillAtAndBelowThePassiveSpeedTheOptimumHasNoPositiveWork) {
  // At V_passive(0.5, -0.1) = 0.5697 the collisional walk has no push-off (S17); there and below
  // it (S19: gaits with a shorter leg) the optimiser's C_inf is 0 to 1e-4 of the lift sin G
  // (measured -3.1e-6 absolute at V_passive, where C(N) falls to 0 as 1/n and the quadratic fit
  // overshoots), and all the work is negative, D sin G.
  const double slope = -0.1, step = 0.5;
  const double passive = *PassiveWalking(step, slope).speed;
  for (const double speed : {passive, 0.5}) {
    const OptimizeResult r = SolveOnASlope(speed, step, slope);
    ASSERT_EQ(r.status, SolveStatus::kConverged) << "V = " << speed;
    EXPECT_NEAR(*r.cost_extrapolated_quadratic, 0.0, 1e-4 * std::abs(std::sin(slope))) << "V = " << speed;
    EXPECT_NEAR(r.trajectory.negative_work, step * std::sin(slope), 1e-4 * step) << "V = " << speed;
  }
}

TEST(SolveTest, AnImpossibleForceBoundIsReportedNotConverged) {
  // The leg must carry the weight on average: F_max below 1 admits no periodic gait.
  GaitProblem p = At(0.5, 0.5);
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

TEST(GridTest, EndRefinementHalvesTheIntervalsTowardEachEnd) {
  GaitProblem p;
  p.intervals = 10;
  for (int k = 0; k <= 10; ++k) EXPECT_DOUBLE_EQ(p.knot_fraction(k), k / 10.0);
  EXPECT_EQ(p.grid_size(), 10.0);
  p.end_refinement = 3;
  // Intervals h/8, h/4, h/2, h, h, h, h, h/2, h/4, h/8: the stance is 5.75 h.
  EXPECT_DOUBLE_EQ(p.grid_size(), 5.75);
  const double lengths[] = {0.125, 0.25, 0.5, 1, 1, 1, 1, 0.5, 0.25, 0.125};
  double sum = 0;
  for (int k = 0; k < 10; ++k) {
    EXPECT_NEAR(p.knot_fraction(k), sum / 5.75, 1e-15) << k;
    sum += lengths[k];
  }
  EXPECT_EQ(p.knot_fraction(10), 1.0);
  p.intervals = 5;
  EXPECT_THROW(ValidateProblem(p), std::invalid_argument);
  p.intervals = 6;  // all six intervals refined: h/8, h/4, h/2, h/2, h/4, h/8
  EXPECT_DOUBLE_EQ(p.grid_size(), 1.75);
  EXPECT_DOUBLE_EQ(p.knot_fraction(3), 0.5);
  // A decision vector of 4 intervals cannot come from a grid with 3 refined intervals at each end.
  GaitProblem coarse = p;
  coarse.end_refinement = 0;
  coarse.intervals = 4;
  EXPECT_THROW(ResampleDecision(RandomStart(coarse, 1, 0), p), std::invalid_argument);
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

TEST(SolveTest, ResampledKnotStatesFollowTheMotion) {
  // The walking-like start's knot states lie on the pendulum arc; resampled from 8 intervals to 12
  // (not a multiple) and to 24 they must match the arc sampled directly, to the O(h^4) of cubic
  // Hermite interpolation (O(h^3) for its derivative, the velocities), on the even grid and on the
  // end-refined one, whose interior intervals are 8/5.5 times longer. V != D, so that the stance
  // time D/V = 1.25 enters h.
  for (int m : {0, 2}) {
    GaitProblem coarse;
    coarse.speed = 0.4;
    coarse.intervals = 8;
    coarse.end_refinement = m;
    const double scale = std::pow(8 / coarse.grid_size(), 4);
    for (int n : {12, 24}) {
      GaitProblem fine = coarse;
      fine.intervals = n;
      const StartPoint resampled = ResampleStart(WalkingStart(coarse), fine);
      const StartPoint direct = WalkingStart(fine);
      ASSERT_EQ(resampled.knot_states.size(), static_cast<size_t>(n + 1));
      for (int i = 0; i <= n; ++i) {
        const MassState& a = resampled.knot_states[i];
        const MassState& b = direct.knot_states[i];
        EXPECT_NEAR(a.x, b.x, 2e-6 * scale) << m << ", " << n << ": " << i;
        EXPECT_NEAR(a.y, b.y, 2e-6 * scale) << m << ", " << n << ": " << i;
        EXPECT_NEAR(a.xdot, b.xdot, 5e-5 * scale) << m << ", " << n << ": " << i;
        EXPECT_NEAR(a.ydot, b.ydot, 5e-5 * scale) << m << ", " << n << ": " << i;
      }
    }
  }
}

TEST(SolveTest, ArcKnotStatesLetMultipleShootingCrossALongSlowStance) {
  // At V = 0.1, D = 1.6 the pendular run creeps over the top for ~15 time units; a single shot of
  // the start's forces leaves the arc long before the end. Started from the arc's own states,
  // multiple shooting finds the pendular run.
  GaitProblem p = At(0.1, 1.6, 16);
  const StartPoint start = PendularStart(p);
  const GaitTrajectory shot = EvaluateGait(p, start.z);
  EXPECT_GT(std::abs(shot.takeoff.x - start.knot_states.back().x), 0.1);
  const SolveRecord r = SolveFromMultipleShooting(p, start, 16, SolveOptions());
  ASSERT_EQ(r.status, SolveStatus::kConverged) << r.solver_result;
  EXPECT_EQ(ClassifyGait(p, EvaluateGait(p, r.z)).label, GaitLabel::kPendularRunning);
  // N = 16 spreads each collision over ~1 time unit: within 50 % of the collisional optimum,
  // against ~20 for the impulsive run.
  const double analytic = OptimalPendularRun(0.1, 1.6).cost;
  EXPECT_GT(r.cost, analytic);
  EXPECT_LT(r.cost, 1.5 * analytic);
}

TEST(SolveTest, TheLongestSlowStanceIsJudgedOnItsContinuityAndSaysSo) {
  // At V = 0.1, D = 1.9 (step period 19, largest Floquet multiplier ~6e6) the single shot of z
  // amplifies integration error past the feasibility tolerance. A multiple-shooting point is then
  // reported with its segment starts, and a note saying how it was judged, exactly when the single
  // shot of z alone misses the tolerance; its cost is that of z with the restarts, on which every
  // start and segment count that converges must agree (the single shots of the same points
  // disagree by up to 1 %).
  GaitProblem p = At(0.1, 1.9, 32);
  const SolveOptions o;
  std::vector<double> costs;
  int judged_on_continuity = 0;
  for (const StartPoint& start : {PendularStart(p), WalkingStart(p)}) {
    for (int segments : {8, 16, 32}) {
      const SolveRecord r = SolveFromMultipleShooting(p, start, segments, o);
      if (r.status != SolveStatus::kConverged) continue;
      EXPECT_LE(r.max_violation, o.feasibility_tol);
      Transcription single(p);
      const bool noted = r.solver_result.find("judged on its continuity") != std::string::npos;
      EXPECT_EQ(noted, !r.segment_starts.empty()) << r.solver_result;
      EXPECT_EQ(noted, single.MaxViolation(r.z) > o.feasibility_tol) << r.solver_result;
      if (noted) {
        ++judged_on_continuity;
        EXPECT_EQ(static_cast<int>(r.segment_starts.size()), segments - 1);
      }
      const GaitTrajectory t = EvaluateGait(p, r.z, r.segment_starts);
      EXPECT_EQ(r.cost, t.cost);
      EXPECT_EQ(ClassifyGait(p, t).label, GaitLabel::kPendularRunning);
      costs.push_back(r.cost);
    }
  }
  ASSERT_GE(costs.size(), 4u);
  EXPECT_GE(judged_on_continuity, 1);
  const auto [lo, hi] = std::minmax_element(costs.begin(), costs.end());
  EXPECT_LT(*hi / *lo - 1, 1e-6);
  EXPECT_LT(*hi, 1.5 * OptimalPendularRun(0.1, 1.9).cost);
}

TEST(SolveTest, TheResultDoesNotDependOnTheThreadCount) {
  // (0.3, 1.5) on N = 8, 16: the walking- and running-like starts fail by single shooting and are
  // retried by multiple shooting (two records each), then the warm start on N = 16 continues from
  // N = 8's best. With 1 and 2 threads every record must be the same, bit for bit, but its seconds.
  GaitProblem p = At(0.3, 1.5);
  SolveOptions o;
  o.intervals = {8, 16};
  o.starts = 3;
  o.jobs = 1;
  const OptimizeResult serial = Optimize(p, o);
  o.jobs = 2;
  const OptimizeResult parallel = Optimize(p, o);
  ASSERT_EQ(serial.status, SolveStatus::kConverged);
  ASSERT_EQ(serial.solves.size(), parallel.solves.size());
  int retried = 0;
  for (size_t i = 0; i < serial.solves.size(); ++i) {
    const SolveRecord& a = serial.solves[i];
    const SolveRecord& b = parallel.solves[i];
    retried += a.segments > 1;
    EXPECT_EQ(a.intervals, b.intervals) << i;
    EXPECT_EQ(a.segments, b.segments) << i;
    EXPECT_EQ(a.start, b.start) << i;
    EXPECT_EQ(a.start_index, b.start_index) << i;
    EXPECT_EQ(a.status, b.status) << i;
    EXPECT_EQ(a.solver_result, b.solver_result) << i;
    EXPECT_EQ(a.cost, b.cost) << i;
    EXPECT_EQ(a.smoothed_cost, b.smoothed_cost) << i;
    EXPECT_EQ(a.max_violation, b.max_violation) << i;
    EXPECT_EQ(a.evaluations, b.evaluations) << i;
    EXPECT_EQ(a.z, b.z) << i;
    ASSERT_EQ(a.segment_starts.size(), b.segment_starts.size()) << i;
    for (size_t j = 0; j < a.segment_starts.size(); ++j) {
      const MassState &u = a.segment_starts[j], &v = b.segment_starts[j];
      EXPECT_TRUE(u.x == v.x && u.y == v.y && u.xdot == v.xdot && u.ydot == v.ydot) << i << ", " << j;
    }
  }
  EXPECT_GE(retried, 2);
  EXPECT_EQ(serial.best_per_grid, parallel.best_per_grid);
  EXPECT_EQ(serial.solve_index, parallel.solve_index);
  EXPECT_EQ(serial.z, parallel.z);
  EXPECT_EQ(serial.trajectory.cost, parallel.trajectory.cost);
  ASSERT_TRUE(serial.cost_extrapolated && parallel.cost_extrapolated);
  EXPECT_EQ(*serial.cost_extrapolated, *parallel.cost_extrapolated);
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

TEST(SolveTest, StartsFollowFromTheSeedAlone) {
  // The random starts are std::seed_seq and std::mt19937_64, both defined bit for bit by the C++
  // standard, and 53-bit uniforms: the same on every standard library and platform. The expected
  // decision vectors come from an independent implementation of those definitions
  // (tests/optimize/random_start_ref.py, itself checked on the standard's 10000th mt19937_64 output), at
  // the default problem (V = D = 0.5, N = 16), seed 42 start 3 and a seed above 2^32, start 0.
  const GaitProblem p;
  const std::vector<double> seed42_start3 = {
      -0.29940263981282644, 0.403109218569611,  0.7409400585889612, 0.12962307772108705, 2.4612382459414586,
      2.890102871392296,    2.1098749117053783, 1.3521165738684788, 0.4826837440413744,  0.2095496586466925,
      1.6173886061377152,   1.7843654980551367, 1.2838993142254975, 1.7088573577161352,  1.7708803042970331,
      2.0725392945220094,   0.699550372047535,  1.1918422382514582, 1.0217056442595687,  2.8696796598850516,
      2.244491369902287,    0.6718745516463789};
  const std::vector<double> seed_above_2_32 = {
      -0.4417320931820361, 0.33464411244297704, 0.7483472948057396, -0.2758470224830887, 0.9031711270247916,
      0.239799751847516,   1.9622821182746548,  2.9136521841400382, 2.5084003672727726,  3.121332652091994,
      1.8284930189710893,  0.1196013380671614,  1.5377463957361064, 0.687417937573174,   0.6491712228857197,
      1.5543076798876663,  0.6098751275142259,  2.4296177862918773, 2.6447903287073222,  1.8434969111326969,
      1.8582637071084602,  0.5964701085599278};
  const auto expect = [](const Eigen::VectorXd& z, const std::vector<double>& expected) {
    ASSERT_EQ(z.size(), static_cast<Eigen::Index>(expected.size()));
    for (size_t i = 0; i < expected.size(); ++i) EXPECT_DOUBLE_EQ(z[i], expected[i]) << "z[" << i << "]";
  };
  expect(RandomStart(p, 42, 3), seed42_start3);
  expect(RandomStart(p, (std::uint64_t{1} << 40) | 7, 0), seed_above_2_32);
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
