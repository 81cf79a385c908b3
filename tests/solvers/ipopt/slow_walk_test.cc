// IPOPT where the paper's SLSQP path is slowest: the slow walk (V, D) = (0.1, 0.5) on
// the end-refined grid (m = 2) up to N = 256, by a chain of warm solves from N = 8.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "analytic/collisional.h"
#include "optimize/optimize.h"
#include "solvers/ipopt/ipopt_solver.h"

namespace gaitopt {
namespace {

GaitProblem SlowWalk(int intervals) {
  GaitProblem p;
  p.speed = 0.1;
  p.step_length = 0.5;
  p.intervals = intervals;
  p.end_refinement = 2;
  return p;
}

struct Chain {
  std::vector<GaitProblem> problems;
  std::vector<IpoptRecord> records;
};

// Cold at N = 8 from the walking start, then each grid warm from the previous optimum.
const Chain& SlowWalkChain() {
  static const Chain chain = [] {
    Chain c;
    GaitProblem p = SlowWalk(8);
    c.problems.push_back(p);
    c.records.push_back(SolveWithIpopt(p, WalkingStart(p)));
    IpoptOptions warm;
    warm.warm_start = true;
    for (int n = 16; n <= 256; n *= 2) {
      StartPoint solved;
      solved.z = c.records.back().z;
      solved.knot_states = c.records.back().knot_states;
      p.intervals = n;
      c.problems.push_back(p);
      c.records.push_back(SolveWithIpopt(p, ResampleStart(solved, p), warm));
    }
    return c;
  }();
  return chain;
}

// C(n) of the chain's three finest grids, N = 64, 128, 256 (n = grid_size()), and whether all three
// converged.
struct FinestGrids {
  std::vector<double> n, cost;
  bool converged = true;
};
FinestGrids FinestThree(const Chain& c) {
  FinestGrids f;
  for (size_t i = c.records.size() - 3; i < c.records.size(); ++i) {
    f.converged = f.converged && c.records[i].status == SolveStatus::kConverged;
    f.n.push_back(c.problems[i].grid_size());
    f.cost.push_back(c.records[i].cost);
  }
  return f;
}

// Every grid to N = 256. At N = 128 and 256 IPOPT's line search may stall at the noise floor of the
// integration, which stalls depending on rounding (the reference BLAS or OpenBLAS); such a point is
// converged only if its own KKT residuals are within the noise (docs/transcription.md, "IPOPT's
// stalls at the noise floor"), so every grid must converge whatever the BLAS.
TEST(SlowWalkTest, EveryGridOfTheWarmChainToN256Converges) {
  const Chain& c = SlowWalkChain();
  ASSERT_EQ(c.problems.back().intervals, 256);
  for (size_t i = 0; i < c.records.size(); ++i) {
    const IpoptRecord& r = c.records[i];
    EXPECT_EQ(r.status, SolveStatus::kConverged)
        << r.ipopt_status << ", N = " << c.problems[i].intervals << ", " << r.iterations << " iterations";
    EXPECT_LT(r.max_violation, 1e-9) << "N = " << c.problems[i].intervals;
  }
}

// At N = 32 the paper's SLSQP (an independent solver on the single-shooting transcription),
// started from IPOPT's optimum, finds nothing cheaper: the sparse form's optimum is the paper's
// problem's. 1e-9 relative, as the agreement at (0.5, 0.5) (ipopt_solver_test, kCostAgreement).
TEST(SlowWalkTest, SlsqpFromIpoptsOptimumAtN32KeepsItsCost) {
  const Chain& c = SlowWalkChain();
  const size_t i = 2;
  ASSERT_EQ(c.problems[i].intervals, 32);
  ASSERT_EQ(c.records[i].status, SolveStatus::kConverged);
  const SolveRecord slsqp = SolveFrom(c.problems[i], c.records[i].z, SolveOptions{});
  ASSERT_EQ(slsqp.status, SolveStatus::kConverged) << slsqp.solver_result;
  EXPECT_NEAR(slsqp.smoothed_cost, c.records[i].smoothed_cost, 1e-9 * slsqp.smoothed_cost);
}

// C(n) = C_inf + a/n + b/n^2 + ... (T8; n = grid_size()): successive differences of the finest
// grids shrink as the differences of 1/n, a ratio r = (C(128) - C(256)) / (C(64) - C(128)) of
// (1/n_128 - 1/n_256) / (1/n_64 - 1/n_128) = 0.485 for a pure 1/n series; the b/n^2 term moves it
// by O(b/(a n)). Measured 0.4846: C(256) lies where the 1/n extrapolation of C(64) and C(128) puts
// it, to 3e-7 of 2e-4 (the distance from C(128)). Asserted within 0.02 of the 1/n ratio: a
// grid that stalled off its optimum, or a solve on the wrong branch, moves it by far more.
TEST(SlowWalkTest, TheFinestGridsConvergeAsOneOverN) {
  const FinestGrids f = FinestThree(SlowWalkChain());
  ASSERT_TRUE(f.converged);
  const std::vector<double>& n = f.n;
  const std::vector<double>& cost = f.cost;
  const double ratio = (cost[1] - cost[2]) / (cost[0] - cost[1]);
  const double one_over_n = (1 / n[1] - 1 / n[2]) / (1 / n[0] - 1 / n[1]);
  EXPECT_NEAR(ratio, one_over_n, 0.02)
      << "C(64), C(128), C(256) = " << cost[0] << ", " << cost[1] << ", " << cost[2];
}

// The quadratic Richardson extrapolation (T8) of C(64), C(128), C(256) is the collisional walk's
// C_walk = D V_I^2 / (8 - 2 D^2) at (0.1, 0.5), the N -> infinity limit of walking
// (docs/collisional.md): measured 8.3e-6 (relative) above it, asserted within 2e-5, a fifth of the
// map's 1e-4 goal; the linear one through C(128), C(256), measured 2.7e-5 below, within 1e-4.
TEST(SlowWalkTest, ExtrapolatesToTheCollisionalWalk) {
  const FinestGrids f = FinestThree(SlowWalkChain());
  ASSERT_TRUE(f.converged);
  const std::vector<double>& n = f.n;
  const std::vector<double>& cost = f.cost;
  const double analytic = InvertedPendulumWalk(0.1, 0.5).cost;
  EXPECT_NEAR(ExtrapolateCost(n, cost, 2), analytic, 2e-5 * analytic);
  EXPECT_NEAR(ExtrapolateCost({n[1], n[2]}, {cost[1], cost[2]}, 1), analytic, 1e-4 * analytic);
}

}  // namespace
}  // namespace gaitopt
