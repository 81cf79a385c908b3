// The answer's estimated error bounds its real error where the analytic optimum is known
// (docs/optimizing.md, "The answer and its error"): IPOPT on N = 8 .. 128 at a spread of
// points across the map, each judged against analytic/'s AnalyticOptimum, which never steers the
// answer. Prints, per point, what the rule's terms were and the fraction of |C_finest - C_inf| the
// error needed beyond the fits' disagreement ("need"), for the measurements in the docs.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ostream>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "solvers/ipopt/ipopt_solver.h"

namespace gaitopt {
namespace {

struct Point {
  double speed, step;
  const char* where;
};

// Walking, pendular and impulsive running, short steps (D = 0.1), the slow corner (V 0.12-0.25)
// and long steps near V = 1.
const Point kPoints[] = {
    {0.5, 0.5, "walking"},          {0.4, 0.7, "walking"},          {0.3, 1.0, "walking, long"},
    {0.7, 1.0, "pendular"},         {1.0, 1.5, "pendular, long"},   {0.8, 1.2, "pendular"},
    {0.9, 1.8, "near V = 1, long"}, {1.1, 1.6, "near V = 1, long"}, {1.5, 0.5, "impulsive"},
    {2.0, 0.8, "impulsive"},        {0.25, 0.1, "short step"},      {0.5, 0.1, "short step"},
    {1.0, 0.1, "short step"},       {0.12, 0.3, "slow corner"},     {0.18, 0.33, "slow corner"},
    {0.25, 0.25, "slow corner"},    {0.2, 0.6, "slow corner"},
};

void PrintTo(const Point& p, std::ostream* os) { *os << "(V, D) = (" << p.speed << ", " << p.step << ")"; }

class AnswerErrorTest : public ::testing::TestWithParam<Point> {};

// `optimize`'s grids (8, 16, 32 refined up to 64) or five grids to N = 128, on its end-refined grid
// or on the paper's even grid.
void Check(const Point& pt, bool fine, int end_refinement) {
  GaitProblem p;
  p.speed = pt.speed;
  p.step_length = pt.step;
  p.end_refinement = end_refinement;
  SolveOptions o;
  o.intervals = fine ? std::vector<int>{8, 16, 32, 64, 128} : std::vector<int>{8, 16, 32};
  o.starts = 4;  // on every grid, as `optimize` solves
  o.refine_tol = fine ? 0 : 2.5e-4;  // `optimize`'s refinement, to --max-knots 64
  o.jobs = 0;
  o.solver = IpoptSolver();
  const OptimizeResult r = Optimize(p, o);
  ASSERT_EQ(r.status, SolveStatus::kConverged);
  const CollisionalGaits analytic = AnalyticOptimum(p.speed, p.step_length, 0);
  const double optimum = analytic.optimal_cost;
  const CostAnswer a = AnswerCost(r);
  // The rule's terms, relative, for the docs' table.
  std::vector<double> n, c;
  for (size_t g = 0; g < r.best_per_grid.size(); ++g) {
    if (r.best_per_grid[g] < 0) continue;
    GaitProblem q = r.problem;
    q.intervals = r.options.intervals[g];
    n.push_back(q.grid_size());
    c.push_back(r.solves[r.best_per_grid[g]].cost);
  }
  double lin = 0, quad = 0, quad_prev = 0;  // Q_prev = Q where there are only three grids
  if (c.size() >= 3) {
    lin = ExtrapolateCost(n, c, 1);
    quad = ExtrapolateCost(n, c, 2);
    quad_prev = quad;
  }
  if (c.size() >= 4) {
    quad_prev = ExtrapolateCost({n.begin(), n.end() - 1}, {c.begin(), c.end() - 1}, 2);
  }
  const double err = std::abs(a.value - optimum);
  std::printf("MEASURE %s m %d %-18s V %.2f D %.2f %-18s %-17s grids %zu  true %.2e  |Q-L| %.2e  |Q-Qp| %.2e  |Cf-Q| %.2e  "
              "need %.2e  pm %.2e  true/pm %.2f  bounds %d\n",
              fine ? "N<=128" : "8,16,32", end_refinement, pt.where, pt.speed, pt.step, GaitLabelName(r.features.label), a.source, c.size(), err / optimum,
              std::abs(quad - lin) / optimum, std::abs(quad - quad_prev) / optimum,
              std::abs(c.back() - quad) / optimum,
              std::max(0.0, err - std::max(std::abs(quad - lin), std::abs(quad - quad_prev))) / std::abs(c.back() - quad),
              a.estimated_error.value_or(0) / optimum, err / a.estimated_error.value_or(1e-300),
              static_cast<int>(ForceBoundActive(r)) + static_cast<int>(StanceBoundActive(r)));
  // Judged only where the gait found is the analytic optimum's and no bound stands (an active
  // bound's effect is a re-solve's to estimate, not the series').
  if (ForceBoundActive(r) || StanceBoundActive(r)) return;                       // a bound is active
  if (r.features.label != analytic.optimal) return;  // another gait than the analytic optimum's
  ASSERT_TRUE(a.estimated_error.has_value());
  EXPECT_LE(err, *a.estimated_error + 1e-9 * optimum)
      << a.source << " " << a.value << " vs the analytic " << optimum << ", estimated error "
      << *a.estimated_error;
}

TEST_P(AnswerErrorTest, OnTheDefaultGrids) { Check(GetParam(), false, 2); }
TEST_P(AnswerErrorTest, OnFiveGridsToN128) { Check(GetParam(), true, 2); }
TEST_P(AnswerErrorTest, OnThePapersEvenGrid) { Check(GetParam(), true, 0); }

INSTANTIATE_TEST_SUITE_P(Map, AnswerErrorTest, ::testing::ValuesIn(kPoints));

}  // namespace
}  // namespace gaitopt
