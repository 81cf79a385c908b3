// The series tendon in both transcriptions (docs/transcription.md, "The series tendon", T13): the
// muscle's smoothed work with the spring's loading at touchdown, its exact derivatives against
// central differences, the two transcriptions against each other and against the exact muscle work
// of model/, and the rigid leg as the limit k -> infinity.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <string>
#include <tuple>

#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "tests/transcription/finite_differences.h"
#include "tests/transcription/sparse_values.h"
#include "transcription/multiple_shooting.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

// The tolerances of free_step_test.cc: first derivatives to 1e-6 of a row, the Hessian against
// differences of gradients integrated to 1e-9 to 1e-4.
constexpr double kGradientTolerance = 1e-6;
constexpr double kHessianTolerance = 1e-4;

// Parameters: weighted (downhill -0.2 with Margaria's weights (4, 1/1.2)), and the free step (with
// a swing cost c = 0.05, k = 4).
using Case = std::tuple<bool, bool>;

// A tendon of stiffness 8 at V = 0.6, D = 0.7, N = 8 with an end-refined grid (m = 2).
GaitProblem TendonProblem(const Case& c, double stiffness = 8) {
  GaitProblem p;
  p.speed = 0.6;
  p.step_length = 0.7;
  p.intervals = 8;
  p.end_refinement = 2;
  p.tendon_stiffness = stiffness;
  if (std::get<0>(c)) {
    p.slope = -0.2;
    p.positive_work_weight = 4;
    p.negative_work_weight = 1 / 1.2;
  }
  if (std::get<1>(c)) {
    p.free_step = true;
    p.swing_cost = 0.05;
  }
  return p;
}

// A random start with a flight (stance 0.8 of the period) and forces of order 1, so that the
// touchdown's F_0 and the force slopes F' are not 0; D appended with the free step.
Eigen::VectorXd TendonStart(const GaitProblem& p, int index) {
  Eigen::VectorXd z = RandomStart(p, 2027, index);
  z[DecisionLayout::stance_time(p.intervals)] = 0.8 * p.step_time();
  EXPECT_GT(std::abs(z[DecisionLayout::kForce0]), 0.05);
  if (!p.free_step) return z;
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

std::string Name(const Case& c) {
  return std::string(std::get<0>(c) ? "weighted_downhill" : "level") + (std::get<1>(c) ? "_free_step" : "");
}

class TendonTranscriptionTest : public ::testing::TestWithParam<Case> {};

TEST_P(TendonTranscriptionTest, SingleShootingGradientMatchesCentralDifferences) {
  const GaitProblem p = TendonProblem(GetParam());
  Transcription t(p);
  for (int index = 0; index < 2; ++index) {
    const Eigen::VectorXd z = TendonStart(p, index);
    const TranscriptionValues& v = t.Evaluate(z);
    Eigen::MatrixXd exact(1 + v.equality.size() + v.inequality.size(), z.size());
    exact << v.cost_gradient, v.equality_jacobian, v.inequality_jacobian;
    const Eigen::MatrixXd fd = testing::CentralDifferences(
        [&](const Eigen::VectorXd& x) { return Values(t, x); }, z, [](Eigen::Index) { return 2e-7; });
    testing::ExpectRowsAgree(exact, fd, kGradientTolerance, 1.0, "start " + std::to_string(index));
  }
}

// The start's single shot as knot states, moved off it so that continuity is not 0.
Eigen::VectorXd SparseStart(const GaitProblem& p) {
  const Eigen::VectorXd z = TendonStart(p, 0);
  const int n0 = DecisionLayout::size(p.intervals);
  Eigen::VectorXd w = ToMultipleShooting(AtStepLength(p, p.step_length), z.head(n0));
  if (p.free_step) {
    w.conservativeResize(w.size() + 1);
    w[w.size() - 1] = p.step_length;
  }
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  for (int k = 0; k <= p.intervals; ++k) {
    for (int i = 0; i < 4; ++i) w[ShootingLayout::state(k) + i] += noise(rng);
  }
  return w;
}

TEST_P(TendonTranscriptionTest, SparseJacobianMatchesCentralDifferences) {
  const GaitProblem p = TendonProblem(GetParam());
  MultipleShooting t(p);
  const Eigen::VectorXd w = SparseStart(p);
  ASSERT_EQ(w.size(), t.num_variables());
  const Eigen::MatrixXd fd =
      testing::CentralDifferences([&](const Eigen::VectorXd& x) { return testing::SparseValues(t, x); }, w,
                                  [](Eigen::Index) { return 2e-7; });
  testing::ExpectRowsAgree(testing::SparseJacobian(t, w), fd, kGradientTolerance, 1.0, "sparse");
}

TEST_P(TendonTranscriptionTest, SparseHessianMatchesDifferencesOfTheLagrangianGradient) {
  // The intervals' tendon terms and the touchdown's 1/k on (F_0, F_0) (with the free step, D's
  // dense row over them).
  const GaitProblem p = TendonProblem(GetParam());
  MultipleShooting t(p);
  const Eigen::VectorXd w = SparseStart(p);
  testing::ExpectSparseHessianAgrees(t, w, 0.7, 11, 1e-6, kHessianTolerance, "sparse");
}

TEST_P(TendonTranscriptionTest, TheTwoTranscriptionsAgreeOnTheCost) {
  // The sparse form at the single shot's own knot states is the same smoothed muscle work, each
  // integrated to 1e-12.
  const GaitProblem p = TendonProblem(GetParam());
  const Eigen::VectorXd z = TendonStart(p, 1);
  const int n0 = DecisionLayout::size(p.intervals);
  Transcription single(p);
  MultipleShooting sparse(p);
  Eigen::VectorXd w = ToMultipleShooting(AtStepLength(p, p.step_length), z.head(n0));
  if (p.free_step) {
    w.conservativeResize(w.size() + 1);
    w[w.size() - 1] = p.step_length;
  }
  const double cost = single.Evaluate(z).cost;
  EXPECT_NEAR(sparse.Cost(w), cost, 1e-9 * (1 + std::abs(cost)));
}

INSTANTIATE_TEST_SUITE_P(Objectives, TendonTranscriptionTest,
                         ::testing::Combine(::testing::Bool(), ::testing::Bool()),
                         [](const auto& info) { return Name(info.param); });

TEST(TendonTranscriptionTest, TheSmoothedCostIsTheExactMuscleCost) {
  // With a tiny smoothing the transcription's C is model/'s exact muscle cost W_m+ / D (the
  // spring's loading F_0^2/(2k) included), and it differs from the leg's by more than that.
  GaitProblem p = TendonProblem({false, false}, 4);
  p.smoothing = 1e-9;
  const Eigen::VectorXd z = TendonStart(p, 0);
  Transcription t(p);
  const GaitTrajectory g = EvaluateGait(p, z);
  EXPECT_NEAR(t.Evaluate(z).cost, g.muscle_positive_work / p.step_length, 1e-8);
  EXPECT_DOUBLE_EQ(g.cost, g.muscle_positive_work / p.step_length);
  EXPECT_GT(std::abs(g.cost - g.positive_work / p.step_length), 1e-3);
}

TEST(TendonTranscriptionTest, AStiffTendonApproachesTheRigidLeg) {
  // k = 1e9 differs from the rigid leg (k = inf, the paper) by O(F^2/k) in cost and gradient.
  for (const bool weighted : {false, true}) {
    const GaitProblem rigid = TendonProblem({weighted, false}, std::numeric_limits<double>::infinity());
    const Eigen::VectorXd z = TendonStart(rigid, 0);
    Transcription a(rigid), b(TendonProblem({weighted, false}, 1e9));
    const TranscriptionValues& va = a.Evaluate(z);
    const TranscriptionValues& vb = b.Evaluate(z);
    EXPECT_NEAR(vb.cost, va.cost, 1e-6 * (1 + std::abs(va.cost)));
    EXPECT_LT((vb.cost_gradient - va.cost_gradient).cwiseAbs().maxCoeff(),
              1e-5 * (1 + va.cost_gradient.norm()));
    MultipleShooting sa(rigid), sb(TendonProblem({weighted, false}, 1e9));
    const Eigen::VectorXd w = ToMultipleShooting(rigid, z);
    EXPECT_NEAR(sb.Cost(w), sa.Cost(w), 1e-6 * (1 + std::abs(va.cost)));
  }
}

}  // namespace
}  // namespace gaitopt
