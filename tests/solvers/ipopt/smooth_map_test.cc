// The sparse form's integration as one smooth map (stance::IntegrateSmooth): a replayed step
// sequence is as accurate as the adaptive integration, and central differences of the cost along
// a direction agree with its exact gradient where the adaptive integration's are noisy.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "model/stance.h"
#include "optimize/optimize.h"
#include "tests/solvers/ipopt/walk_problem.h"
#include "transcription/multiple_shooting.h"

namespace gaitopt {
namespace {

using testing::Walk;

// One interval of a walking stance, h = 0.1, with a leg power that changes sign inside.
stance::IntervalParams Interval(double force_a, double force_b) {
  stance::IntervalParams p;
  p.force_a = force_a;
  p.force_b = force_b;
  p.h = 0.1;
  p.delta_per_h = 0.01;
  p.delta = p.delta_per_h * p.h;
  return p;
}

stance::SensitivityState Start(double x, double y, double xdot, double ydot) {
  stance::SensitivityState s{};
  s[0] = x;
  s[1] = y;
  s[2] = xdot;
  s[3] = ydot;
  return s;
}

// A sequence adapted at one point, replayed at a point 1 % away in the forces and 1e-4 in the
// state, where its error estimate stays within the tolerances (measured 0.55), against the
// adaptive integration at that point: both are controlled to 1e-12 (state, work) and 1e-9
// (sensitivities) per step over 21 steps, so 1e-11 and 1e-8 absolute (the columns are O(1));
// measured 2e-14, 2e-13 and 2e-10.
TEST(SmoothMapTest, AReplayedSequenceMatchesTheAdaptiveIntegration) {
  stance::StepSequence steps;
  stance::SensitivityState adapted = Start(-0.24, 0.97, 0.45, 0.11);
  stance::AdaptWithSensitivities(Interval(0.9, 1.3), adapted, steps);
  ASSERT_GE(steps.size(), 3u);
  double sum = 0;
  for (const double step : steps) sum += step;
  EXPECT_NEAR(sum, 1.0, 1e-15);
  // At its own point the replay is the adapted integration, step for step, and every step was
  // accepted by the controller at kAdaptFraction of the tolerances.
  stance::SensitivityState again = Start(-0.24, 0.97, 0.45, 0.11);
  EXPECT_LE(stance::ReplayWithSensitivities(Interval(0.9, 1.3), steps, again), stance::kAdaptFraction);
  EXPECT_EQ(again, adapted);

  const stance::IntervalParams moved = Interval(0.909, 1.287);
  const stance::SensitivityState start = Start(-0.2399, 0.96995, 0.4501, 0.1099);
  stance::SensitivityState replayed = start, adaptive = start;
  const double error = stance::ReplayWithSensitivities(moved, steps, replayed);
  stance::IntegrateWithSensitivities(moved, adaptive);
  EXPECT_LE(error, stance::kReplayErrorLimit);
  EXPECT_GT(error, 0.0);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(replayed[i], adaptive[i], 1e-11) << "component " << i;
  for (int i = 5; i < stance::kSensitivityState; ++i) {
    EXPECT_NEAR(replayed[i], adaptive[i], 1e-8) << "component " << i;
  }
  // IntegrateSmooth keeps the sequence there, and replays exactly what ReplayWithSensitivities does.
  stance::StepSequence kept = steps;
  stance::SensitivityState smooth = start;
  EXPECT_FALSE(stance::IntegrateSmooth(moved, smooth, kept));
  EXPECT_EQ(kept, steps);
  EXPECT_EQ(smooth, replayed);
}

// Far from where it was adapted (forces three times larger) a sequence's estimate exceeds the
// tolerances and IntegrateSmooth adapts a new one, which is the adaptive integration's to its
// tolerance.
TEST(SmoothMapTest, ASequenceFarFromItsPointIsAdaptedAnew) {
  stance::StepSequence steps;
  stance::SensitivityState y = Start(-0.24, 0.97, 0.45, 0.11);
  stance::AdaptWithSensitivities(Interval(0.9, 1.3), y, steps);
  const stance::StepSequence first = steps;
  const stance::IntervalParams far = Interval(2.7, 3.9);
  stance::SensitivityState replayed = Start(-0.24, 0.97, 0.45, 0.11);
  EXPECT_GT(stance::ReplayWithSensitivities(far, first, replayed), stance::kReplayErrorLimit);
  stance::SensitivityState smooth = Start(-0.24, 0.97, 0.45, 0.11);
  stance::SensitivityState adaptive = smooth;
  EXPECT_TRUE(stance::IntegrateSmooth(far, smooth, steps));
  EXPECT_NE(steps, first);
  stance::IntegrateWithSensitivities(far, adaptive);
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(smooth[i], adaptive[i], 1e-11) << "component " << i;
}

// The cost of the sparse form along a random direction d through a point off the optimum.
struct Line {
  Eigen::VectorXd z, d;
};
Line RandomLine(const GaitProblem& p, unsigned seed) {
  // Off the walking start's arc (where the leg power is 0 at every knot, on the smoothing's kink)
  // by noise of 0.02 in the knot states and 0.1 in the forces.
  Line line;
  line.z = ToMultipleShooting(p, WalkingStart(p).z);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  for (int k = 0; k <= p.intervals; ++k) {
    for (int i = 0; i < 4; ++i) line.z[ShootingLayout::state(k) + i] += 0.02 * unit(rng);
    line.z[ShootingLayout::force(k)] += 0.1 * unit(rng);
  }
  line.d.resize(line.z.size());
  for (int i = 0; i < line.z.size(); ++i) line.d[i] = unit(rng);
  return line;
}

// Relative errors of central differences of the cost along d at steps 1e-4 ... 1e-7 against the
// exact directional derivative, for `cost` (z -> C).
template <class Cost>
std::vector<double> DifferenceErrors(const Cost& cost, const Line& line, double exact) {
  std::vector<double> errors;
  for (const double t : {1e-5, 1e-6, 1e-7, 1e-8}) {
    const double difference = (cost(line.z + t * line.d) - cost(line.z - t * line.d)) / (2 * t);
    errors.push_back(std::abs(difference - exact) / std::abs(exact));
  }
  return errors;
}

class SmoothCostTest : public ::testing::TestWithParam<int> {};

TEST_P(SmoothCostTest, CentralDifferencesAgreeWithTheGradientAtEveryStep) {
  const GaitProblem p = Walk(16, GetParam());
  const Line line = RandomLine(p, 3);
  MultipleShooting smooth(p);
  Eigen::VectorXd gradient(smooth.num_variables());
  smooth.CostGradient(line.z, gradient);
  const double exact = gradient.dot(line.d);
  const long adapted = smooth.adaptations();
  const auto replayed =
      DifferenceErrors([&](const Eigen::VectorXd& z) { return smooth.Cost(z); }, line, exact);
  // A fresh instance per point: every evaluation adapts its own steps, as the paper's path does.
  const auto adaptive =
      DifferenceErrors([&](const Eigen::VectorXd& z) { return MultipleShooting(p).Cost(z); }, line, exact);
  EXPECT_EQ(smooth.adaptations(), adapted) << "the differences left the sequences of z";
  // Steps 1e-5, 1e-6, 1e-7, 1e-8. On the replayed map the error is the truncation, O(t^2) (measured
  // 3.8e-7 at 1e-5 and 3.8e-9 at 1e-6 on the even grid), down to rounding, ~1e-16 C / t (1e-10
  // at 1e-7, 1e-9 at 1e-8).
  EXPECT_LT(replayed[1], 1e-8);
  EXPECT_LT(replayed[2], 1e-9);
  EXPECT_LT(replayed[3], 1e-8);
  EXPECT_NEAR(replayed[0] / replayed[1], 100.0, 5.0) << "not O(t^2): the map is not smooth on this scale";
  // The adaptive map re-chooses its steps at every point: its differences at 1e-7 carry the ~1e-13
  // noise of the integration and miss by 2.5e-9 ... 4.5e-9 (measured), past the replayed map's
  // bound. That the test tells the two apart is its power.
  EXPECT_GT(adaptive[2], 1e-9);
}

INSTANTIATE_TEST_SUITE_P(Grids, SmoothCostTest, ::testing::Values(0, 2));

}  // namespace
}  // namespace gaitopt
