// On a slope and with the muscle-work weights: the net leg work per step is D sin G, uphill is
// downhill run backwards, the weights change the cost and not the gait, and the gaits
// extrapolate to the slope's collisional gaits.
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

}  // namespace
}  // namespace gaitopt
