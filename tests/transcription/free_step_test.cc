// The free step (docs/swing-cost.md, "The free step"): D as the last decision variable of both
// transcriptions, its derivatives against central differences, and at any D the fixed step's
// transcription plus the swing cost.
#include <gtest/gtest.h>

#include <random>
#include <string>

#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "tests/transcription/finite_differences.h"
#include "tests/transcription/sparse_values.h"
#include "transcription/multiple_shooting.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

// The tolerances of gradient_test.cc and multiple_shooting_test.cc: central differences of
// functions integrated to 1e-12 agree with exact first derivatives to 1e-6 (relative), and the
// Hessian with differences of gradients integrated to 1e-9 to 1e-4.
constexpr double kGradientTolerance = 1e-6;
constexpr double kHessianTolerance = 1e-4;

// A free-step problem at V = 0.6 with a swing cost c = 0.05, k = 4 (k = 3 with `weighted`, on a
// slope of -0.3 with the muscle-work weights (4, 1/1.2)).
GaitProblem FreeProblem(int intervals, bool weighted) {
  GaitProblem p;
  p.speed = 0.6;
  p.step_length = 0.7;
  p.intervals = intervals;
  p.end_refinement = 2;
  p.swing_cost = 0.05;
  p.free_step = true;
  if (weighted) {
    p.swing_exponent = 3;
    p.slope = -0.3;
    p.positive_work_weight = 4;
    p.negative_work_weight = 1 / 1.2;
  }
  return p;
}

// A random start at D = 0.7 with a stance of 0.8 of the period (a flight, so that its terms are
// not 0), and D appended.
Eigen::VectorXd FreeStart(const GaitProblem& p, int index) {
  Eigen::VectorXd z = RandomStart(p, 2024, index);
  z[DecisionLayout::stance_time(p.intervals)] = 0.8 * p.step_time();
  Eigen::VectorXd x(z.size() + 1);
  x << z, p.step_length;
  return x;
}

Eigen::VectorXd Values(Transcription& t, const Eigen::VectorXd& z) {
  const TranscriptionValues& v = t.Evaluate(z);
  Eigen::VectorXd out(1 + v.equality.size() + v.inequality.size());
  out << v.cost, v.equality, v.inequality;
  return out;
}

class FreeStepTest : public ::testing::TestWithParam<bool> {};

TEST_P(FreeStepTest, SingleShootingGradientMatchesCentralDifferences) {
  const GaitProblem p = FreeProblem(8, GetParam());
  Transcription t(p);
  ASSERT_EQ(t.num_variables(), DecisionLayout::size(8) + 1);
  ASSERT_EQ(t.step_index(), t.num_variables() - 1);
  for (int index = 0; index < 2; ++index) {
    const Eigen::VectorXd z = FreeStart(p, index);
    const TranscriptionValues& v = t.Evaluate(z);
    Eigen::MatrixXd exact(1 + v.equality.size() + v.inequality.size(), z.size());
    exact << v.cost_gradient, v.equality_jacobian, v.inequality_jacobian;
    const Eigen::MatrixXd fd = testing::CentralDifferences(
        [&](const Eigen::VectorXd& x) { return Values(t, x); }, z, [](Eigen::Index) { return 2e-7; });
    testing::ExpectRowsAgree(exact, fd, kGradientTolerance, 1.0, "start " + std::to_string(index));
  }
}

TEST_P(FreeStepTest, AtItsDTheFreeStepIsTheFixedStepPlusTheSwingCost) {
  // The same stance, flight and constraints; the objective adds C_swing(D); one more row, the
  // flight time's tau_s - D/V, which is the fixed step's bound on tau_s.
  const GaitProblem p = FreeProblem(16, GetParam());
  const Eigen::VectorXd z = FreeStart(p, 0);
  Transcription free_step(p);
  Transcription fixed(AtStepLength(p, z[z.size() - 1]));
  const TranscriptionValues a = free_step.Evaluate(z);
  const TranscriptionValues& b = fixed.Evaluate(z.head(z.size() - 1));
  const double swing = SwingCostPerDistance(p.speed, p.step_length, p.swing_cost, p.swing_exponent);
  EXPECT_NEAR(a.cost, b.cost + swing, 1e-15 * (1 + a.cost));
  EXPECT_EQ((a.equality - b.equality).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_EQ((a.inequality.head(p.intervals + 1) - b.inequality).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_DOUBLE_EQ(a.inequality[p.intervals + 1],
                   z[DecisionLayout::stance_time(p.intervals)] - p.step_length / p.speed);
}

TEST_P(FreeStepTest, MultipleShootingSegmentsCarryD) {
  // SLSQP's multiple-shooting variant: D after the segment states.
  const GaitProblem p = FreeProblem(8, GetParam());
  const int segments = 2;
  Transcription t(p, segments);
  const Eigen::VectorXd z = FreeStart(p, 1);
  Eigen::VectorXd w(t.num_variables());
  const int n0 = DecisionLayout::size(p.intervals);
  w.head(n0) = z.head(n0);
  const MassState s = EvaluateGait(p, z.head(n0)).knots[p.intervals / segments];
  w.segment<4>(n0) << s.x + 0.01, s.y - 0.02, s.xdot + 0.03, s.ydot;
  w[t.step_index()] = p.step_length;
  ASSERT_EQ(t.step_index(), n0 + 4);
  const TranscriptionValues& v = t.Evaluate(w);
  Eigen::MatrixXd exact(1 + v.equality.size() + v.inequality.size(), w.size());
  exact << v.cost_gradient, v.equality_jacobian, v.inequality_jacobian;
  const Eigen::MatrixXd fd = testing::CentralDifferences(
      [&](const Eigen::VectorXd& x) { return Values(t, x); }, w, [](Eigen::Index) { return 2e-7; });
  testing::ExpectRowsAgree(exact, fd, kGradientTolerance, 1.0, "two segments");
}

// The knot states of the start moved off its single shot, so that continuity is not 0.
Eigen::VectorXd SparseStart(const GaitProblem& p) {
  const Eigen::VectorXd z = FreeStart(p, 0);
  Eigen::VectorXd w = ToMultipleShooting(p, z.head(z.size() - 1));
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  for (int k = 0; k <= p.intervals; ++k) {
    for (int i = 0; i < 4; ++i) w[ShootingLayout::state(k) + i] += noise(rng);
  }
  return w;
}

TEST_P(FreeStepTest, SparseJacobianMatchesCentralDifferences) {
  const GaitProblem p = FreeProblem(8, GetParam());
  MultipleShooting t(p);
  const Eigen::VectorXd w = SparseStart(p);
  ASSERT_EQ(w.size(), t.num_variables());
  EXPECT_EQ(StepLengthOf(p, w), p.step_length);
  const Eigen::MatrixXd fd =
      testing::CentralDifferences([&](const Eigen::VectorXd& x) { return testing::SparseValues(t, x); }, w,
                                  [](Eigen::Index) { return 2e-7; });
  testing::ExpectRowsAgree(testing::SparseJacobian(t, w), fd, kGradientTolerance, 1.0, "sparse");
}

TEST_P(FreeStepTest, SparseHessianMatchesDifferencesOfTheLagrangianGradient) {
  // D's dense row: the cost's 1/D against every variable the work depends on, the swing cost's
  // curvature, and the flight's t_f = D/V - tau_s against the liftoff velocity and tau_s.
  const GaitProblem p = FreeProblem(8, GetParam());
  MultipleShooting t(p);
  const Eigen::VectorXd w = SparseStart(p);
  testing::ExpectSparseHessianAgrees(t, w, 0.7, 7, 3e-6, kHessianTolerance, "sparse");
}

INSTANTIATE_TEST_SUITE_P(Objectives, FreeStepTest, ::testing::Values(false, true),
                         [](const auto& info) { return info.param ? "weighted_downhill" : "level"; });

}  // namespace
}  // namespace gaitopt
