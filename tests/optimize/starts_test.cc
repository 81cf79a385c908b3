// The starts and the grids: the end-refined grid, resampling a gait onto another grid, the arc
// starts' knot states, and random starts that follow from the seed alone.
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

}  // namespace
}  // namespace gaitopt
