// IPOPT on the sparse multiple-shooting form against the paper's SLSQP path, at the
// canonical walk (V, D) = (0.5, 0.5), on the even and the end-refined (m = 2) grid.
#include "solvers/ipopt/ipopt_solver.h"

#include <gtest/gtest.h>

#include <atomic>
#include <map>
#include <tuple>

#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "tests/solvers/ipopt/walk_problem.h"
#include "transcription/multiple_shooting.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

using testing::Walk;

// SLSQP's best solve per grid, N = 8, 16, 32 (Optimize's defaults: 4 starts per grid).
const OptimizeResult& Slsqp(int end_refinement) {
  static std::map<int, OptimizeResult> results;
  if (!results.count(end_refinement)) {
    SolveOptions o;
    o.intervals = {8, 16, 32};
    results.emplace(end_refinement, Optimize(Walk(32, end_refinement), o));
  }
  return results.at(end_refinement);
}

// Parameters: (end refinement m, grid index into N = 8, 16, 32).
class IpoptAgreementTest : public ::testing::TestWithParam<std::tuple<int, int>> {
 protected:
  const SolveRecord& SlsqpBest() const {
    const OptimizeResult& r = Slsqp(std::get<0>(GetParam()));
    const int index = r.best_per_grid.at(std::get<1>(GetParam()));
    EXPECT_GE(index, 0);
    return r.solves.at(index);
  }
  GaitProblem Problem() const { return Walk(SlsqpBest().intervals, std::get<0>(GetParam())); }
};

TEST_P(IpoptAgreementTest, SlsqpOptimumHasTheSameCostAndClosesContinuity) {
  const SolveRecord& slsqp = SlsqpBest();
  const GaitProblem p = Problem();
  ASSERT_EQ(slsqp.status, SolveStatus::kConverged);
  MultipleShooting sparse(p);
  const Eigen::VectorXd w = ToMultipleShooting(p, slsqp.z);
  Transcription paper(p);
  // The knot states come from EvaluateGait's exact integration, the cost from the sensitivity
  // integration: both at 1e-12 per interval.
  EXPECT_NEAR(sparse.Cost(w), paper.Evaluate(slsqp.z).cost, 1e-11);
  EXPECT_NEAR(sparse.Cost(w), slsqp.smoothed_cost, 1e-11);
  Eigen::VectorXd g(sparse.num_constraints());
  sparse.Constraints(w, g);
  EXPECT_LT(g.head(4 * p.intervals).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(g.segment<4>(4 * p.intervals).cwiseAbs().maxCoeff(), 1e-7);  // SLSQP's own periodicity
}

// Agreement of the smoothed costs of IPOPT's and SLSQP's optima, relative. Both integrate every
// interval to 1e-12 per step, but IPOPT's map replays the step sequences adapted at an earlier
// iterate (stance::IntegrateSmooth) where SLSQP's adapts anew at the optimum: the two maps differ
// by the integration error itself, measured 1.5e-10 ... 2.8e-10 relative at N <= 32 (<= 4e-12
// when both adapted at every point). 1e-9 here; the issue asks 1e-8.
constexpr double kCostAgreement = 1e-9;

// IPOPT's optimum matches SLSQP's in the smoothed objective both minimise to kCostAgreement,
// from SLSQP's optimum and cold from the walking start; our own recheck of the single shot holds it feasible
// to 1e-9. The exact cost (integral of [F l']^+, not minimised by either) of two points this close on a flat
// optimum differs more: measured <= 3.4e-8 relative, 1e-7 here.
TEST_P(IpoptAgreementTest, ReachesSlsqpsCost) {
  const SolveRecord& slsqp = SlsqpBest();
  const GaitProblem p = Problem();
  StartPoint warm;
  warm.z = slsqp.z;
  for (const StartPoint& start : {warm, WalkingStart(p)}) {
    const IpoptRecord r = SolveWithIpopt(p, start);
    EXPECT_EQ(r.status, SolveStatus::kConverged) << r.ipopt_status << ", N = " << p.intervals;
    EXPECT_NEAR(r.smoothed_cost, slsqp.smoothed_cost, kCostAgreement * slsqp.smoothed_cost)
        << "N = " << p.intervals << ", m = " << p.end_refinement << ", " << r.iterations << " iterations";
    EXPECT_NEAR(r.cost, slsqp.cost, 1e-7 * slsqp.cost) << "N = " << p.intervals;
    EXPECT_LT(r.max_violation, 1e-9) << "N = " << p.intervals;
    Transcription paper(p);
    EXPECT_NEAR(paper.Evaluate(r.z).cost, r.smoothed_cost, 1e-9 * r.smoothed_cost);
  }
}

// Warm from SLSQP's optimum on N/2, resampled (states by Hermite interpolation), with the
// warm-start pushes of 1e-9: the same optimum as SLSQP's on N, to kCostAgreement.
TEST(IpoptWarmStartTest, FromTheCoarserGridReachesSlsqpsCost) {
  for (const int m : {0, 2}) {
    for (const int grid : {1, 2}) {
      const OptimizeResult& r = Slsqp(m);
      const SolveRecord& coarse = r.solves.at(r.best_per_grid.at(grid - 1));
      const SolveRecord& fine = r.solves.at(r.best_per_grid.at(grid));
      const GaitProblem p = Walk(fine.intervals, m);
      const StartPoint start = ResampleStart(SolvedStart(Walk(coarse.intervals, m), coarse.z), p);
      IpoptOptions o;
      o.warm_start = true;
      const IpoptRecord x = SolveWithIpopt(p, start, o);
      EXPECT_EQ(x.status, SolveStatus::kConverged)
          << x.ipopt_status << ", N = " << p.intervals << ", m = " << m;
      EXPECT_NEAR(x.smoothed_cost, fine.smoothed_cost, kCostAgreement * fine.smoothed_cost)
          << "N = " << p.intervals << ", m = " << m;
      EXPECT_LT(x.max_violation, 1e-9);
    }
  }
}

// A warm start of the impulsive run (1.5, 0.5), N = 32 -> 64: with its forces scaled (the
// default, stance 3e-3 of the period) IPOPT reaches the optimum it reaches unscaled, or a cheaper
// one, in fewer than half the iterations (docs/transcription.md, "Warm starts of impulsive gaits":
// 12 against 60 iterations), and only such warm starts are scaled.
TEST(IpoptWarmStartTest, AnImpulsiveRunsForcesAreScaled) {
  GaitProblem p;
  p.speed = 1.5;
  p.step_length = 0.5;
  p.force_max = 1e5;
  p.intervals = 32;
  const IpoptRecord coarse = SolveWithIpopt(p, StartPoint{RunningStart(p), {}});
  ASSERT_EQ(coarse.status, SolveStatus::kConverged) << coarse.ipopt_status;
  ASSERT_LT(coarse.z[DecisionLayout::stance_time(32)], 0.1 * p.step_time());
  GaitProblem fine = p;
  fine.intervals = 64;
  const StartPoint start = ResampleStart(SolvedStart(p, coarse.z), fine);
  IpoptOptions scaled;
  scaled.warm_start = true;
  IpoptOptions unscaled = scaled;
  unscaled.warm_force_scaling_below = 0;
  const IpoptRecord a = SolveWithIpopt(fine, start, scaled);
  const IpoptRecord b = SolveWithIpopt(fine, start, unscaled);
  ASSERT_EQ(a.status, SolveStatus::kConverged) << a.ipopt_status;
  ASSERT_EQ(b.status, SolveStatus::kConverged) << b.ipopt_status;
  EXPECT_TRUE(a.force_scaled);
  EXPECT_FALSE(b.force_scaled);
  EXPECT_LE(a.cost, b.cost * (1 + 1e-9));
  EXPECT_LT(2 * a.iterations, b.iterations) << a.iterations << " against " << b.iterations;
  // A walk's stance fills the period: its warm starts keep IPOPT's own scaling.
  const OptimizeResult& walk = Slsqp(2);
  const SolveRecord& w = walk.solves.at(walk.best_per_grid.at(1));
  const GaitProblem q = Walk(32, 2);
  const IpoptRecord x = SolveWithIpopt(q, ResampleStart(SolvedStart(Walk(16, 2), w.z), q), scaled);
  EXPECT_FALSE(x.force_scaled);
}

// F_max = 0.5 body weights cannot hold the mass up for a step (as cli.infeasible_bound): never
// "converged", whatever IPOPT says, and the recheck's violation is reported.
TEST(IpoptInfeasibleTest, TooWeakALegIsNotConverged) {
  GaitProblem p = Walk(8, 0);
  p.force_max = 0.5;
  StartPoint start = WalkingStart(p);
  start.z.segment(DecisionLayout::kForce0, p.intervals + 1) =
      start.z.segment(DecisionLayout::kForce0, p.intervals + 1).cwiseMin(p.force_max);
  const IpoptRecord r = SolveWithIpopt(p, start);
  EXPECT_NE(r.status, SolveStatus::kConverged) << r.ipopt_status;
  EXPECT_GT(r.max_violation, 1e-7) << r.ipopt_status;
}

// IpoptOptions::stop already set: the iteration callback ends IPOPT's first iteration, and the
// solve is not converged.
TEST(IpoptStopTest, TheIterationCallbackEndsTheSolve) {
  const GaitProblem p = Walk(32, 0);
  std::atomic<bool> stop{true};
  IpoptOptions o;
  o.stop = &stop;
  const IpoptRecord r = SolveWithIpopt(p, WalkingStart(p), o);
  EXPECT_EQ(r.ipopt_status, "User_Requested_Stop");
  EXPECT_LE(r.iterations, 1);
  EXPECT_NE(r.status, SolveStatus::kConverged);
}

// One judge (JudgeSolve): stopped after one iteration from the walking-like start, IPOPT ends at a
// point that violates the constraints and has not terminated, which is failed, as under SLSQP, not
// infeasible.
TEST(IpoptStopTest, AnUnterminatedInfeasiblePointIsFailed) {
  const GaitProblem p = Walk(32, 0);
  IpoptOptions o;
  o.max_iter = 1;
  const IpoptRecord r = SolveWithIpopt(p, WalkingStart(p), o);
  ASSERT_GT(r.max_violation, 1e-7) << r.ipopt_status;
  EXPECT_EQ(r.ipopt_status, "Maximum_Iterations_Exceeded");
  EXPECT_EQ(r.status, SolveStatus::kFailed);
}

// Our recheck decides, not IPOPT: the same (deterministic) solve judged with a feasibility
// tolerance below its own single-shot violation is infeasible although IPOPT succeeded.
TEST(IpoptInfeasibleTest, TheRecheckOverridesIpoptsSuccess) {
  const GaitProblem p = Walk(8, 0);
  const IpoptRecord first = SolveWithIpopt(p, WalkingStart(p));
  ASSERT_EQ(first.status, SolveStatus::kConverged) << first.ipopt_status;
  ASSERT_GT(first.max_violation, 0.0);
  IpoptOptions o;
  o.feasibility_tol = 0.5 * first.max_violation;
  const IpoptRecord again = SolveWithIpopt(p, WalkingStart(p), o);
  EXPECT_EQ(again.ipopt_status, first.ipopt_status);
  EXPECT_EQ(again.status, SolveStatus::kInfeasible);
}

// IPOPT's acceptable level, made loose enough to be met after one iteration: a start at IPOPT's
// own optimum, with the warm settings, so that the stop is feasible (our recheck passes).
IpoptRecord AcceptableStopAtTheOptimum(IpoptOptions o) {
  const GaitProblem p = Walk(8, 0);
  const IpoptRecord optimum = SolveWithIpopt(p, WalkingStart(p));
  EXPECT_EQ(optimum.status, SolveStatus::kConverged) << optimum.ipopt_status;
  StartPoint start;
  start.z = optimum.z;
  start.knot_states = optimum.knot_states;
  o.warm_start = true;
  o.extra = {{"acceptable_iter", "1"},
             {"acceptable_tol", "1e10"},
             {"acceptable_constr_viol_tol", "1e10"},
             {"acceptable_dual_inf_tol", "1e10"},
             {"acceptable_compl_inf_tol", "1e10"}};
  for (const auto& [name, value] : o.extra) EXPECT_EQ(CheckIpoptOption(name, value), "");
  IpoptRecord r = SolveWithIpopt(p, start, o);
  EXPECT_EQ(r.ipopt_status, "Solved_To_Acceptable_Level");
  EXPECT_LE(r.max_violation, o.feasibility_tol);
  // The warm barrier (mu 1e-9) lowers the cold optimum's C by its barrier term, ~2.5e-8.
  EXPECT_NEAR(r.smoothed_cost, optimum.smoothed_cost, 1e-7 * optimum.smoothed_cost);
  return r;
}

// One iteration from the optimum leaves IPOPT's multipliers (not carried from the first solve)
// far from their optimum, so our KKT check refuses the stop: each restart stops there again, and
// the solve is never "converged", although its point is the optimum.
TEST(IpoptAcceptableTest, AnAcceptableStopIsRestartedAndNotConverged) {
  const IpoptRecord r = AcceptableStopAtTheOptimum({});
  EXPECT_GT(r.kkt.stationarity, IpoptOptions{}.stall_stationarity_tol);
  EXPECT_EQ(r.restarts, IpoptOptions{}.restarts_when_stalled);
  EXPECT_FALSE(r.converged_within_noise);
  EXPECT_EQ(r.status, SolveStatus::kFailed);
}

// The restarts share the first run's max_iter: with a budget of two iterations, and a stop after
// each, there is one restart, not three.
TEST(IpoptAcceptableTest, TheRestartsShareTheIterationBudget) {
  IpoptOptions o;
  o.max_iter = 2;
  const IpoptRecord r = AcceptableStopAtTheOptimum(o);
  EXPECT_EQ(r.iterations, 2);
  EXPECT_EQ(r.restarts, 1);
  EXPECT_EQ(r.status, SolveStatus::kFailed);
}

// The same stop within stall tolerances that admit its residuals is converged, with no restart.
TEST(IpoptAcceptableTest, AStopWithinTheStallTolerancesIsConverged) {
  IpoptOptions o;
  o.stall_stationarity_tol = 1e3;
  o.stall_complementarity_tol = 1e3;
  o.constr_viol_tol = 1e-3;
  const IpoptRecord r = AcceptableStopAtTheOptimum(o);
  EXPECT_EQ(r.restarts, 0) << r.kkt.stationarity << " " << r.kkt.complementarity << " "
                           << r.kkt.constraint_violation;
  EXPECT_TRUE(r.converged_within_noise);
  EXPECT_EQ(r.status, SolveStatus::kConverged);
}

// Our own KKT residuals (gradient, Jacobian transpose times IPOPT's multipliers, bound
// multipliers) vanish at IPOPT's converged points, as IPOPT's own error does (tol 1e-8, scaled by
// obj_scaling_factor 1000, and mu ~1e-9 of the warm and 1e-12 of the cold runs' ends): 1e-10 and
// 1e-11 unscaled, two and one orders below the stall tolerances. A sign wrong in any term makes
// the residual O(1e-2).
TEST(IpoptKktTest, OurResidualsVanishAtIpoptsOptimum) {
  for (const int m : {0, 2}) {
    for (const int n : {8, 32}) {
      const GaitProblem p = Walk(n, m);
      const IpoptRecord r = SolveWithIpopt(p, WalkingStart(p));
      ASSERT_EQ(r.ipopt_status, "Solve_Succeeded") << "N = " << n << ", m = " << m;
      EXPECT_LT(r.kkt.stationarity, 1e-10) << "N = " << n << ", m = " << m;
      EXPECT_LT(r.kkt.complementarity, 1e-11) << "N = " << n << ", m = " << m;
      EXPECT_LT(r.kkt.constraint_violation, 1e-11) << "N = " << n << ", m = " << m;
    }
  }
}

// The continuation in the smoothing width (first delta = c h, then the problem's own) is a way to
// the same optimum: at the slow walk (0.1, 0.5), where delta is 4e-4 of c h, its C equals the
// direct solve's to 1e-9 (relative), as the two solvers' agreement; at V = 0.8 (delta = c h
// already) there is no first solve.
TEST(IpoptContinuationTest, ReachesTheDirectSolvesOptimum) {
  for (const int n : {8, 32}) {
    GaitProblem p = Walk(n, 2);
    p.speed = 0.1;
    IpoptOptions direct;
    direct.smoothing_continuation_ratio = 0;
    direct.max_iter = 3000;  // the direct solve is the slow way (hundreds of iterations), not wrong
    const IpoptRecord a = SolveWithIpopt(p, WalkingStart(p), direct);
    const IpoptRecord b = SolveWithIpopt(p, WalkingStart(p));
    ASSERT_EQ(a.status, SolveStatus::kConverged) << a.ipopt_status << ", N = " << n;
    ASSERT_EQ(b.status, SolveStatus::kConverged) << b.ipopt_status << ", N = " << n;
    EXPECT_EQ(a.continuation_iterations, 0);
    EXPECT_GT(b.continuation_iterations, 0);
    EXPECT_NEAR(b.smoothed_cost, a.smoothed_cost, 1e-9 * a.smoothed_cost) << "N = " << n;
    EXPECT_NEAR(b.cost, a.cost, 1e-9 * a.cost) << "N = " << n;
  }
  GaitProblem fast = Walk(8, 2);
  fast.speed = 0.8;
  EXPECT_EQ(SolveWithIpopt(fast, WalkingStart(fast)).continuation_iterations, 0);
}

// A continuation that does not converge (two iterations allowed per run) is followed by the
// direct solve, and its iterations still count: 2 at delta = c h, then 2 direct.
TEST(IpoptContinuationTest, AFailedContinuationStillCountsItsIterations) {
  GaitProblem p = Walk(8, 2);
  p.speed = 0.1;
  IpoptOptions o;
  o.max_iter = 2;
  const IpoptRecord r = SolveWithIpopt(p, WalkingStart(p), o);
  EXPECT_NE(r.status, SolveStatus::kConverged);
  EXPECT_EQ(r.continuation_iterations, 0);
  EXPECT_EQ(r.iterations, 4);
}

// On the longest slow stance of the map, (0.1, 1.9) (19 pendulum times), the single shot of every
// optimum misses the tolerance, and Optimize judges the gait on its knot states. The continuation's
// stages are judged by IPOPT's end, not by that single shot: before, the first stage counted as
// failed there, the continuation was skipped, and the direct solves took hundreds of iterations.
TEST(IpoptContinuationTest, ALongStanceWhoseSingleShotMissesGoesThroughBothStages) {
  GaitProblem p = Walk(16, 2);
  p.speed = 0.1;
  p.step_length = 1.9;
  const IpoptRecord r = SolveWithIpopt(p, PendularStart(p));
  EXPECT_TRUE(SolvedByIpopt(r)) << r.ipopt_status;
  EXPECT_GT(r.continuation_iterations, 0);
  EXPECT_EQ(r.status, SolveStatus::kInfeasible);  // the single shot: judged on the knot states instead
  EXPECT_GT(r.max_violation, 1e-7);
}

INSTANTIATE_TEST_SUITE_P(Grids, IpoptAgreementTest,
                         ::testing::Combine(::testing::Values(0, 2), ::testing::Values(0, 1, 2)),
                         [](const auto& info) {
                           return "m" + std::to_string(std::get<0>(info.param)) + "_N" +
                                  std::to_string(8 << std::get<1>(info.param));
                         });

}  // namespace
}  // namespace gaitopt
