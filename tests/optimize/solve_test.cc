// The optimiser discovers the paper's three gaits, and its costs converge to the analytic ones:
// the multi-start over grids, refinement, the coarser grids solved again, the stop flag, an
// external solver, and results that do not depend on the thread count.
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
  // At (0.1, 1.587), with seeded starts on N = 8 only, the pendular run's basin is continued onto
  // every grid by warm starts from its own solution: its C(N) falls on each grid (a fit through a
  // dearer local optimum on one grid once gave C_inf = 0.017 against the analytic 0.160), with an
  // order near 1, toward the collisional optimum. The N = 8 optimum comes through multiple
  // shooting, and so do the warm starts from it (docs/transcription.md, "Multiple shooting").
  GaitProblem p = At(0.1, 1.5869565217391304);
  p.end_refinement = 2;
  SolveOptions o;
  o.starts = 3;
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.features.label, GaitLabel::kPendularRunning);
  std::vector<double> costs;
  for (int best : r.best_per_grid) {
    ASSERT_GE(best, 0);
    costs.push_back(r.solves[best].cost);
  }
  const double analytic = OptimalPendularRun(p.speed, p.step_length).cost;
  EXPECT_GT(costs[0], costs[1]);
  EXPECT_GT(costs[1], costs[2]);
  EXPECT_GT(costs[2], analytic);
  ASSERT_TRUE(r.observed_order.has_value());
  EXPECT_NEAR(*r.observed_order, 1.0, 0.7);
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
      // A generic start may also end in another local optimum (here one of the six solves, an
      // "other" gait at C = 22.8, a basin the multi-start drops); the pendular runs must agree.
      if (ClassifyGait(p, t).label == GaitLabel::kPendularRunning) costs.push_back(r.cost);
    }
  }
  ASSERT_GE(costs.size(), 3u);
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

}  // namespace
}  // namespace gaitopt
