// The sparse multiple-shooting transcription: exact sparse derivatives against central
// differences, and the paper's transcription's cost at a common point.
#include "transcription/multiple_shooting.h"

#include <gtest/gtest.h>

#include <random>
#include <string>
#include <tuple>

#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "tests/transcription/finite_differences.h"
#include "tests/transcription/sparse_values.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

// As tests/transcription/gradient_test.cc: central differences with step 1e-6 of functions integrated
// to 1e-12 agree with exact derivatives to ~1e-7 relative; 2e-7 on the end-refined grid, whose
// short end intervals make the smoothed work's third derivative large.
constexpr double kRelativeTolerance = 1e-6;

// On a slope, with the muscle-work weights (4, 1/1.2) too, whose cost adds the energy change
// between the end knots (S2c).
GaitProblem Problem(int intervals, int end_refinement, double slope = 0) {
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.6;
  p.intervals = intervals;
  p.end_refinement = end_refinement;
  p.slope = slope;
  if (slope != 0) {
    p.positive_work_weight = 4;
    p.negative_work_weight = 1 / 1.2;
  }
  return p;
}

// The walking start with every knot state moved off the single shot, so that continuity is not 0,
// and a flight of a tenth of the step period, so that the flight's terms are not 0.
Eigen::VectorXd PerturbedStart(const GaitProblem& p, unsigned seed) {
  Eigen::VectorXd z = WalkingStart(p).z;
  z[DecisionLayout::stance_time(p.intervals)] = 0.9 * p.step_time();
  Eigen::VectorXd w = ToMultipleShooting(p, z);
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-0.02, 0.02);
  for (int k = 0; k <= p.intervals; ++k) {
    for (int i = 0; i < 4; ++i) w[ShootingLayout::state(k) + i] += noise(rng);
    w[ShootingLayout::force(k)] += 5 * noise(rng);
  }
  return w;
}

// Parameters: the end refinement m, and the slope G (gravity (-sin G, -cos G) in the ground frame).
class SparseDerivativeTest : public ::testing::TestWithParam<std::tuple<int, double>> {};

TEST_P(SparseDerivativeTest, JacobianMatchesCentralDifferences) {
  const GaitProblem p = Problem(8, std::get<0>(GetParam()), std::get<1>(GetParam()));
  const double step = p.end_refinement == 0 ? 1e-6 : 2e-7;
  MultipleShooting t(p);
  const Eigen::VectorXd w = PerturbedStart(p, 11);
  const Eigen::MatrixXd exact = testing::SparseJacobian(t, w);
  const Eigen::MatrixXd fd =
      testing::CentralDifferences([&](const Eigen::VectorXd& x) { return testing::SparseValues(t, x); }, w,
                                  [step](Eigen::Index) { return step; });
  testing::ExpectRowsAgree(exact, fd, kRelativeTolerance, 1.0, "m = " + std::to_string(p.end_refinement));
}

TEST_P(SparseDerivativeTest, HessianMatchesDifferencesOfTheLagrangianGradient) {
  // sigma grad f + J^T lambda assembled from the global sparse Jacobian, differenced here, against
  // the interval-by-interval Hessian: checks its blocks, their overlaps and the flight and leg
  // terms. Both are differences of gradients integrated to 1e-9; 1e-4 of the row's largest entry.
  // Steps of 3e-6: at 1e-5 the differences' own truncation error reached 1.3e-4 of a row at this
  // walking start (it shrinks with the step: 4e-4 at 1e-4; the test passes at 3e-6 and 1e-6 alike).
  const GaitProblem p = Problem(8, std::get<0>(GetParam()), std::get<1>(GetParam()));
  MultipleShooting t(p);
  const Eigen::VectorXd w = PerturbedStart(p, 5);
  testing::ExpectSparseHessianAgrees(t, w, 1, 7, 3e-6, 1e-4, "m = " + std::to_string(p.end_refinement));
}

INSTANTIATE_TEST_SUITE_P(Grids, SparseDerivativeTest,
                         ::testing::Combine(::testing::Values(0, 2), ::testing::Values(0.0, 0.3, -0.4)),
                         [](const auto& info) {
                           const double slope = std::get<1>(info.param);
                           return "m" + std::to_string(std::get<0>(info.param)) +
                                  (slope == 0  ? "_level"
                                   : slope > 0 ? "_uphill"
                                               : "_downhill");
                         });

TEST(MultipleShootingTest, MappingRoundTrips) {
  const GaitProblem p = Problem(8, 0);
  const Eigen::VectorXd z = RandomStart(p, 3, 0);
  const Eigen::VectorXd w = ToMultipleShooting(p, z);
  EXPECT_EQ(ToPaperDecision(p, w), z);
  const std::vector<MassState> shot = EvaluateGait(p, z).knots;
  const std::vector<MassState> knots = KnotStates(p, w);
  ASSERT_EQ(knots.size(), shot.size());
  EXPECT_EQ(knots[5].ydot, shot[5].ydot);
  EXPECT_THROW(ToPaperDecision(p, z), std::invalid_argument);
}

TEST(MultipleShootingTest, AtTheSingleShotItIsThePapersTranscriptionOnASlope) {
  // Knot states taken from the single shot of z: continuity vanishes, and the periodicity rows,
  // the leg lengths and the cost are the paper transcription's, uphill and downhill (the flight's
  // closed form with gravity (-sin G, -cos G) in both).
  for (const double slope : {0.0, 0.35, -0.35}) {
    for (const int m : {0, 2}) {
      const GaitProblem p = Problem(8, m, slope);
      const Eigen::VectorXd z = RandomStart(p, 17, 0);
      MultipleShooting sparse(p);
      Transcription paper(p);
      const Eigen::VectorXd w = ToMultipleShooting(p, z);
      Eigen::VectorXd g(sparse.num_constraints());
      sparse.Constraints(w, g);
      const TranscriptionValues& v = paper.Evaluate(z);
      const int n = p.intervals;
      EXPECT_LT(g.head(4 * n).lpNorm<Eigen::Infinity>(), 1e-9) << "G = " << slope << ", m = " << m;
      for (int i = 0; i < 4; ++i) EXPECT_NEAR(g[4 * n + i], v.equality[i], 1e-9) << "G = " << slope;
      for (int k = 0; k <= n; ++k) EXPECT_NEAR(g[4 * n + 4 + k], v.inequality[k], 1e-9) << "G = " << slope;
      EXPECT_NEAR(sparse.Cost(w), v.cost, 1e-10 * std::abs(v.cost)) << "G = " << slope << ", m = " << m;
    }
  }
}

}  // namespace
}  // namespace gaitopt
