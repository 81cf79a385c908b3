// The paper's claims about its Fig. 3 and 4, as docs/gait-map.md ("The paper's claims, checked")
// states them with numbers: each number there is asserted here.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "analytic/collisional.h"
#include "optimize/optimize.h"

namespace gaitopt {
namespace {

// Claim 1: "People switch from a walk to run at about V = 0.65 and D = 0.95, close to the boundary
// at which walking ceases to be optimal." The boundary is at V = 0.501 at D = 0.95 and passes
// V = 0.65 near D = 0.81; compression-only walking stays feasible up to V = 0.812 at D = 0.95.
TEST(PapersClaimsTest, TheHumanWalkRunTransitionLiesBeyondTheWalkingBoundary) {
  const GaitBoundaries at_095 = AnalyticBoundaries(0.95);
  ASSERT_TRUE(at_095.walk_to_pendular && at_095.walk_feasibility);
  EXPECT_NEAR(*at_095.walk_to_pendular, 0.501, 1e-3);
  EXPECT_NEAR(*at_095.walk_feasibility, 0.812, 1e-3);
  EXPECT_EQ(Collisional(0.45, 0.95).optimal, GaitLabel::kWalking);
  EXPECT_EQ(Collisional(0.65, 0.95).optimal, GaitLabel::kPendularRunning);
  const GaitBoundaries at_081 = AnalyticBoundaries(0.81);
  ASSERT_TRUE(at_081.walk_to_pendular);
  EXPECT_NEAR(*at_081.walk_to_pendular, 0.65, 0.01);
}

// Claim 2: "For large D (= 1.00) and for V ~ 0.8-0.9, flat walking has lower cost than both
// inverted-pendulum walking and impulsive running." At D = 1 it does for 0.789 < V < 0.931: below,
// feasible walking is cheaper; above, impulsive running. The upper end is where
// D / (8 V^2) = D / (8 h), V = sqrt(h) with h = sqrt(1 - D^2 / 4) (docs/collisional.md, F1-F3).
TEST(PapersClaimsTest, FlatWalkingBeatsWalkingAndImpulsiveRunningNearV085AtD1) {
  const double step = 1.0;
  for (double speed : {0.80, 0.85, 0.90, 0.93}) {
    const CollisionalGaits g = Collisional(speed, step);
    const bool beats_walking = !g.walking.feasible || g.flat_walking.cost < g.walking.cost;
    EXPECT_TRUE(beats_walking && g.flat_walking.cost < g.impulsive_running) << "V = " << speed;
  }
  const CollisionalGaits slow = Collisional(0.78, step);
  EXPECT_TRUE(slow.walking.feasible && slow.walking.cost < slow.flat_walking.cost);
  EXPECT_LT(Collisional(0.94, step).impulsive_running, Collisional(0.94, step).flat_walking.cost);
  // The upper end in closed form: the code's two costs cross there, and only there.
  const double crossing = std::sqrt(std::sqrt(1 - step * step / 4));  // 0.9306
  EXPECT_NEAR(ImpulsiveRunCost(crossing, step), FlatWalking(crossing, step).cost, 1e-14);
  EXPECT_LT(FlatWalking(crossing * 0.999, step).cost, ImpulsiveRunCost(crossing * 0.999, step));
  EXPECT_GT(FlatWalking(crossing * 1.001, step).cost, ImpulsiveRunCost(crossing * 1.001, step));
  EXPECT_NEAR(*AnalyticBoundaries(step).walk_feasibility, 0.789, 1e-3);
}

// Claim 3: "Flat walking is never optimal." Over V in [0.1, 2], D in [0.05, 1.9] the flat walk costs
// at least 4e-4 (relative) more than the optimal collisional gait; the margin is least at small D
// near V = 1, where all gaits cost nearly the same.
TEST(PapersClaimsTest, FlatWalkingIsNeverOptimal) {
  double least = INFINITY, least_speed = 0, least_step = 0;
  for (int i = 0; i <= 38; ++i) {
    for (int j = 0; j <= 37; ++j) {
      const double speed = 0.1 + 0.05 * i, step = 0.05 + 0.05 * j;
      const CollisionalGaits g = Collisional(speed, step);
      const double margin = g.flat_walking.cost / g.optimal_cost - 1;
      if (margin < least) least = margin, least_speed = speed, least_step = step;
    }
  }
  EXPECT_GE(least, 4e-4);
  EXPECT_NEAR(least_step, 0.05, 1e-12);
  EXPECT_NEAR(least_speed, 1.0, 0.051);
}

// Claim 4: "Choosing F_min < 0, allowing tensional leg forces, does not affect the optima." At the
// pendular point (0.7, 1.0) the quadratic C_inf with F_min = -10 equals that with F_min = 0 to 5e-6
// (relative), and both are within 3.6e-5 of the analytic optimum (docs/gait-map.md).
TEST(PapersClaimsTest, TensionInTheLegDoesNotChangeThePendularOptimum) {
  GaitProblem p;
  p.speed = 0.7;
  p.step_length = 1.0;
  p.end_refinement = 2;
  const OptimizeResult compressive = Optimize(p, SolveOptions{});
  p.force_min = -10;
  const OptimizeResult tensile = Optimize(p, SolveOptions{});
  ASSERT_EQ(compressive.status, SolveStatus::kConverged);
  ASSERT_EQ(tensile.status, SolveStatus::kConverged);
  EXPECT_EQ(tensile.features.label, GaitLabel::kPendularRunning);
  ASSERT_TRUE(compressive.cost_extrapolated_quadratic && tensile.cost_extrapolated_quadratic);
  EXPECT_NEAR(*tensile.cost_extrapolated_quadratic / *compressive.cost_extrapolated_quadratic, 1.0, 5e-6);
  const double analytic = Collisional(0.7, 1.0).optimal_cost;
  EXPECT_NEAR(*compressive.cost_extrapolated_quadratic / analytic, 1.0, 3.6e-5);
  EXPECT_NEAR(*tensile.cost_extrapolated_quadratic / analytic, 1.0, 3.6e-5);
}

}  // namespace
}  // namespace gaitopt
