// IPOPT where the paper's SLSQP path is slowest (issue 12): the slow walk (V, D) = (0.1, 0.5) on
// the end-refined grid (m = 2) up to N = 256, by a chain of warm solves from N = 8.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "ipopt/ipopt_solver.h"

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

// To N = 64. At N = 128 and 256 whether IPOPT's line search stalls depends on rounding: with the
// reference BLAS every grid converges, with OpenBLAS (a fresh Debian root's) not always, at the
// same costs (docs/transcription.md, "Open: IPOPT at the slow, long steps"; issue 12 open).
TEST(SlowWalkTest, EveryGridOfTheWarmChainToN64Converges) {
  const Chain& c = SlowWalkChain();
  for (size_t i = 0; i < c.records.size(); ++i) {
    if (c.problems[i].intervals > 64) continue;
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
  const Chain& c = SlowWalkChain();
  std::vector<double> n, cost;
  for (size_t i = 3; i < c.records.size(); ++i) {
    n.push_back(c.problems[i].grid_size());
    cost.push_back(c.records[i].cost);
  }
  ASSERT_EQ(n.size(), 3u);
  const double ratio = (cost[1] - cost[2]) / (cost[0] - cost[1]);
  const double one_over_n = (1 / n[1] - 1 / n[2]) / (1 / n[0] - 1 / n[1]);
  EXPECT_NEAR(ratio, one_over_n, 0.02)
      << "C(64), C(128), C(256) = " << cost[0] << ", " << cost[1] << ", " << cost[2];
}

}  // namespace
}  // namespace gaitopt
