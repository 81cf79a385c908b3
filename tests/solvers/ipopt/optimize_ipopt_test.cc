// Optimize with IPOPT as its solver (SolveOptions::solver) against Optimize with the paper's SLSQP:
// the same multi-grid continuation from the same starts must reach the same optimum on every grid.
#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cmath>
#include <ostream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

#include "io/gait_file.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "solvers/ipopt/ipopt_solver.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

struct Case {
  double speed, step;
  int end_refinement;
  GaitLabel label;  // the paper's region (Fig. 3)
  double slope = 0;
  bool margaria_weights = false;  // the muscle-work weights (4, 1/1.2) (S2c)
};

// The canonical walk on both grids, the pendular and the impulsive run, and points across the map:
// slow and long, fast and short, near the walk-run transition.
const Case kCases[] = {
    {0.5, 0.5, 0, GaitLabel::kWalking},
    {0.5, 0.5, 2, GaitLabel::kWalking},
    {0.7, 1.0, 2, GaitLabel::kPendularRunning},
    {1.5, 0.5, 2, GaitLabel::kImpulsiveRunning},
    {0.7, 1.0, 0, GaitLabel::kPendularRunning},
    {1.0, 1.5, 2, GaitLabel::kPendularRunning},
    // Uphill with the muscle-work weights, and downhill.
    {0.5, 0.5, 2, GaitLabel::kWalking, 0.03, true},
    {0.7, 1.0, 2, GaitLabel::kPendularRunning, -0.05, false},
};

SolveOptions Continuation(bool ipopt) {
  SolveOptions o;
  o.intervals = {8, 16, 32, 64};
  o.starts = 3;
  o.starts_on_every_grid = false;  // the map's continuation in N
  o.jobs = 0;
  if (ipopt) o.solver = IpoptSolver();
  return o;
}

class SolverAgreementTest : public ::testing::TestWithParam<Case> {};

void PrintTo(const Case& c, std::ostream* os) {
  *os << "(V, D) = (" << c.speed << ", " << c.step << "), m = " << c.end_refinement << ", G = " << c.slope
      << (c.margaria_weights ? ", weights (4, 1/1.2)" : "");
}

// Per grid, on the smoothed objective both minimise: IPOPT's optimum is never dearer than SLSQP's
// (1e-8 relative, the bound on C(N)), and the cheaper of the two is a fixed point of the
// other solver: started there, it stays within 1e-8 in cost and 1e-3 of the peak force in every
// knot force. Where both reached the same optimum this is their agreement; where IPOPT went lower
// (the impulsive run's pulse shared out among the knots at F_max, SLSQP stopping by ftol
// 2.6e-4 above), SLSQP confirms that IPOPT's point is an optimum. Labels and C_inf as well.
TEST_P(SolverAgreementTest, SameOptimumOnEveryGrid) {
  const Case c = GetParam();
  GaitProblem base;
  base.speed = c.speed;
  base.step_length = c.step;
  base.end_refinement = c.end_refinement;
  base.slope = c.slope;
  if (c.margaria_weights) {
    base.positive_work_weight = 4;
    base.negative_work_weight = 1 / 1.2;
  }
  const OptimizeResult slsqp = Optimize(base, Continuation(false));
  const OptimizeResult ipopt = Optimize(base, Continuation(true));
  ASSERT_EQ(slsqp.status, SolveStatus::kConverged);
  ASSERT_EQ(ipopt.status, SolveStatus::kConverged);
  EXPECT_EQ(slsqp.features.label, c.label);
  EXPECT_EQ(ipopt.features.label, c.label);
  ASSERT_EQ(slsqp.best_per_grid.size(), ipopt.best_per_grid.size());
  for (size_t g = 0; g < slsqp.best_per_grid.size(); ++g) {
    ASSERT_GE(slsqp.best_per_grid[g], 0);
    ASSERT_GE(ipopt.best_per_grid[g], 0);
    const SolveRecord& a = slsqp.solves[slsqp.best_per_grid[g]];
    const SolveRecord& b = ipopt.solves[ipopt.best_per_grid[g]];
    SCOPED_TRACE("N = " + std::to_string(a.intervals));
    ASSERT_EQ(a.intervals, b.intervals);
    ASSERT_TRUE(a.segment_starts.empty() && b.segment_starts.empty());
    EXPECT_EQ(b.solver, "ipopt") << b.solver_result;
    EXPECT_LE(b.smoothed_cost, a.smoothed_cost * (1 + 1e-8));
    GaitProblem p = base;
    p.intervals = a.intervals;
    const bool ipopt_cheaper = b.smoothed_cost < a.smoothed_cost;
    const SolveRecord& best = ipopt_cheaper ? b : a;
    SolveRecord other;
    if (ipopt_cheaper) {
      other = SolveFrom(p, best.z, SolveOptions{});
    } else {
      IpoptOptions warm;
      warm.warm_start = true;
      const IpoptRecord r = SolveWithIpopt(p, SolvedStart(p, best.z), warm);
      other.status = r.status;
      other.smoothed_cost = r.smoothed_cost;
      other.z = r.z;
    }
    ASSERT_EQ(other.status, SolveStatus::kConverged);
    EXPECT_NEAR(other.smoothed_cost, best.smoothed_cost, 1e-8 * best.smoothed_cost);
    const int n = a.intervals;
    const Eigen::VectorXd f_best = best.z.segment(DecisionLayout::kForce0, n + 1);
    const Eigen::VectorXd f_other = other.z.segment(DecisionLayout::kForce0, n + 1);
    EXPECT_LE((f_best - f_other).cwiseAbs().maxCoeff(), 1e-3 * f_best.maxCoeff());
  }
  ASSERT_TRUE(slsqp.cost_extrapolated_quadratic && ipopt.cost_extrapolated_quadratic);
  EXPECT_NEAR(*ipopt.cost_extrapolated_quadratic, *slsqp.cost_extrapolated_quadratic,
              1e-3 * *slsqp.cost_extrapolated_quadratic);
}

INSTANTIATE_TEST_SUITE_P(Map, SolverAgreementTest, ::testing::ValuesIn(kCases),
                         [](const ::testing::TestParamInfo<Case>& info) {
                           const Case& c = info.param;
                           return "V" + std::to_string(static_cast<int>(std::lround(100 * c.speed))) + "_D" +
                                  std::to_string(static_cast<int>(std::lround(100 * c.step))) + "_m" +
                                  std::to_string(c.end_refinement) +
                                  (c.slope == 0  ? ""
                                   : c.slope > 0 ? "_uphill"
                                                 : "_downhill") +
                                  (c.margaria_weights ? "_weighted" : "");
                         });

// IPOPT's solves in parallel threads (its MUMPS is not thread-safe; ipopt_solver.cc serialises it)
// give the result of one thread, bit for bit.
TEST(IpoptOptimizeTest, SameResultOnOneAndTwoThreads) {
  GaitProblem base;
  base.end_refinement = 2;
  SolveOptions o;
  o.intervals = {8, 16};
  o.starts = 4;
  o.solver = IpoptSolver();
  o.jobs = 1;
  const OptimizeResult one = Optimize(base, o);
  o.jobs = 2;
  const OptimizeResult two = Optimize(base, o);
  ASSERT_EQ(one.solves.size(), two.solves.size());
  for (size_t i = 0; i < one.solves.size(); ++i) {
    EXPECT_EQ(one.solves[i].solver_result, two.solves[i].solver_result) << i;
    EXPECT_EQ(one.solves[i].evaluations, two.solves[i].evaluations) << i;
    EXPECT_EQ(one.solves[i].z, two.solves[i].z) << i;
  }
  EXPECT_EQ(one.trajectory.cost, two.trajectory.cost);
}

// The gait file names the solver of every solve; the key of older files stays on SLSQP's.
TEST(IpoptOptimizeTest, GaitFileRecordsTheSolver) {
  GaitProblem base;
  SolveOptions o;
  o.intervals = {8};
  o.starts = 1;
  o.solver = IpoptSolver();
  const OptimizeResult r = Optimize(base, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  const GaitFile g = MakeGaitFile(r, nlohmann::json::object());
  ASSERT_FALSE(g.solves.empty());
  for (const auto& solve : g.solves) {
    EXPECT_EQ(solve.at("solver"), "ipopt");
    EXPECT_EQ(solve.at("solver_result"), "Solve_Succeeded");
    EXPECT_FALSE(solve.contains("nlopt_result"));
  }
}

// A start IPOPT does not converge from (here: two iterations allowed) is solved by SLSQP, on grids
// of at most slsqp_fallback_max_intervals; beyond, it stays failed.
TEST(IpoptOptimizeTest, SlsqpSolvesWhatIpoptDoesNot) {
  GaitProblem base;
  SolveOptions o;
  o.intervals = {8, 16};
  o.starts = 1;
  o.starts_on_every_grid = true;
  o.slsqp_fallback_max_intervals = 8;
  IpoptOptions two_iterations;
  two_iterations.max_iter = 2;
  o.solver = IpoptSolver(two_iterations);
  const OptimizeResult r = Optimize(base, o);
  // N = 8: IPOPT, then SLSQP; N = 16: IPOPT alone, from the walking start, and warm from N = 8 with
  // the warm settings, then with the cold ones.
  ASSERT_EQ(r.solves.size(), 5u);
  EXPECT_EQ(r.solves[0].solver, "ipopt");
  EXPECT_EQ(r.solves[0].solver_result, "Maximum_Iterations_Exceeded");
  EXPECT_NE(r.solves[0].status, SolveStatus::kConverged);
  EXPECT_EQ(r.solves[1].solver, "slsqp");
  EXPECT_EQ(r.solves[1].status, SolveStatus::kConverged);
  for (const int i : {2, 3, 4}) {
    EXPECT_EQ(r.solves[i].solver, "ipopt");
    EXPECT_EQ(r.solves[i].intervals, 16);
  }
  EXPECT_EQ(r.solves[3].start, StartKind::kWarm);
  EXPECT_EQ(r.solves[4].start, StartKind::kWarm);
  EXPECT_NE(r.status, SolveStatus::kConverged);
  // Said in a sentence, among the warnings (the gait file's and stderr's) even of a failed solve.
  const std::optional<std::string> said = SolverFallbackSentence(r);
  ASSERT_TRUE(said.has_value());
  EXPECT_EQ(
      *said,
      "ipopt failed on 4 of its solves and SLSQP took over 1 (N = 8), a grid's best among them; the reported "
      "solve is ipopt's; check the --ipopt-option settings, or use --solver slsqp");
  const std::vector<std::string> warnings = OptimizeWarnings(r);
  ASSERT_FALSE(warnings.empty());
  EXPECT_EQ(warnings.front(), *said);
  GaitProblem p = base;
  p.intervals = 8;
  SolveOptions slsqp = o;
  slsqp.solver = nullptr;
  EXPECT_EQ(r.solves[1].z, SolveFrom(p, WalkingStart(p).z, slsqp).z);
}

// At (1.2, 1.5) two seeded starts fail in IPOPT and are SLSQP's, which stops 1e-4 above the
// optimum of N = 8 (ftol): three basins there, one impulsive run. Their warm starts meet on N = 16
// (to 1e-8), and from there they are one basin, holding every start, on each grid the cheapest of
// the three's optima (docs/optimizing.md, "Basins").
TEST(IpoptOptimizeTest, BasinsThatMeetAreMerged) {
  GaitProblem base;
  base.speed = 1.2;
  base.step_length = 1.5;
  base.force_max = 1e5;
  SolveOptions o;
  o.solver = IpoptSolver(IpoptOptions{});
  const OptimizeResult r = Optimize(base, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  ASSERT_EQ(r.basins.size(), 1u);
  const Basin& b = r.basins[0];
  EXPECT_EQ(b.landed.size(), 4u);
  std::vector<std::string> solvers;
  for (const int s : b.landed) solvers.push_back(r.solves[s].solver);
  EXPECT_NE(std::find(solvers.begin(), solvers.end(), "slsqp"), solvers.end());
  for (size_t g = 0; g < b.per_grid.size(); ++g) {
    ASSERT_GE(b.per_grid[g], 0);
    for (const SolveRecord& s : r.solves) {
      if (s.intervals == r.solves[b.per_grid[g]].intervals && s.status == SolveStatus::kConverged &&
          s.start != StartKind::kRelaxedBound) {
        EXPECT_LE(r.solves[b.per_grid[g]].cost, s.cost * (1 + 1e-6)) << "N = " << s.intervals;
      }
    }
  }
}

// At (0.1, 1.5) the stance lasts most of a step period of 15: IPOPT closes the continuity of its
// knot states, but the single shot of z alone amplifies the integration error past 1e-7. The gait
// is then z restarted from its knot states, as SLSQP's multiple shooting keeps it, and costs what
// SLSQP finds there (1e-6 relative: two solvers, two transcriptions).
TEST(IpoptOptimizeTest, LongStanceIsKeptOnItsKnotStates) {
  GaitProblem base;
  base.speed = 0.1;
  base.step_length = 1.5;
  base.end_refinement = 2;
  SolveOptions o;
  o.intervals = {8};
  o.starts = 1;
  o.solver = IpoptSolver();
  const OptimizeResult r = Optimize(base, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  const SolveRecord& ipopt = r.solves[r.solve_index];
  ASSERT_EQ(ipopt.solver, "ipopt");
  EXPECT_NE(ipopt.solver_result.find("judged on its continuity"), std::string::npos) << ipopt.solver_result;
  EXPECT_EQ(ipopt.segments, 8);
  ASSERT_EQ(ipopt.segment_starts.size(), 7u);
  EXPECT_LE(ipopt.max_violation, o.feasibility_tol);
  GaitProblem p = base;
  p.intervals = 8;
  Transcription single(p);
  EXPECT_GT(single.MaxViolation(ipopt.z), o.feasibility_tol);  // why it was kept on its knots
  EXPECT_EQ(r.segment_starts.size(), 7u);
  EXPECT_DOUBLE_EQ(r.trajectory.cost, EvaluateGait(p, ipopt.z, ipopt.segment_starts).cost);
  SolveOptions slsqp = o;
  slsqp.solver = nullptr;
  const OptimizeResult reference = Optimize(base, slsqp);
  ASSERT_EQ(reference.status, SolveStatus::kConverged);
  EXPECT_NEAR(r.trajectory.cost, reference.trajectory.cost, 1e-6 * reference.trajectory.cost);
}

// SolveOptions::stop set by another thread during IPOPT's solves: its iteration callback ends the
// solve and Optimize throws Interrupted.
TEST(OptimizeIpoptTest, TheStopFlagEndsIpoptsSolve) {
  GaitProblem p;
  p.speed = 0.3;
  p.step_length = 1.5;
  SolveOptions o;
  o.intervals = {8, 16, 32, 64, 128};
  o.solver = IpoptSolver();
  std::atomic<bool> stop{false};
  o.stop = &stop;
  std::thread stopper([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
    stop = true;
  });
  EXPECT_THROW(Optimize(p, o), Interrupted);
  stopper.join();
}

}  // namespace
}  // namespace gaitopt
