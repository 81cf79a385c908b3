// Exact gradients of the transcription against central finite differences.
#include <gtest/gtest.h>

#include <string>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "tests/transcription/finite_differences.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

// Central differences with step 1e-6 carry truncation error ~1e-12 |f'''| and rounding of the
// 1e-12 integration tolerance over 2e-6, ~1e-7 relative: the gradient must agree to 1e-6.
constexpr double kStep = 1e-6;
constexpr double kRelativeTolerance = 1e-6;

// Rows of all functions (cost, equalities, inequalities) stacked, one row per function.
Eigen::MatrixXd Jacobian(Transcription& t, const Eigen::VectorXd& z) {
  const TranscriptionValues& v = t.Evaluate(z);
  Eigen::MatrixXd j(1 + v.equality.size() + v.inequality.size(), z.size());
  j << v.cost_gradient, v.equality_jacobian, v.inequality_jacobian;
  return j;
}

Eigen::VectorXd Values(Transcription& t, const Eigen::VectorXd& z) {
  const TranscriptionValues& v = t.Evaluate(z);
  Eigen::VectorXd out(1 + v.equality.size() + v.inequality.size());
  out << v.cost, v.equality, v.inequality;
  return out;
}

void CheckGradient(const GaitProblem& problem, const Eigen::VectorXd& z, int segments = 1,
                   double step = kStep) {
  Transcription t(problem, segments);
  const Eigen::MatrixXd exact = Jacobian(t, z);
  const Eigen::MatrixXd fd = testing::CentralDifferences(
      [&](const Eigen::VectorXd& x) { return Values(t, x); }, z, [step](Eigen::Index) { return step; });
  testing::ExpectRowsAgree(
      exact, fd, kRelativeTolerance, 1.0,
      "N = " + std::to_string(problem.intervals) + ", m = " + std::to_string(problem.end_refinement));
}

class GradientTest : public ::testing::TestWithParam<int> {};

TEST_P(GradientTest, MatchesCentralDifferencesAtRandomPoints) {
  GaitProblem p;
  p.speed = 0.7;
  p.step_length = 0.8;
  p.intervals = GetParam();
  for (int index = 0; index < 3; ++index) CheckGradient(p, RandomStart(p, 12345, index));
}

TEST_P(GradientTest, MatchesCentralDifferencesAtTheStarts) {
  GaitProblem p;
  p.speed = 1.1;
  p.step_length = 0.5;
  p.intervals = GetParam();
  CheckGradient(p, WalkingStart(p).z);
  CheckGradient(p, RunningStart(p));
}

TEST_P(GradientTest, MultipleShootingMatchesCentralDifferences) {
  // Segment states perturbed away from the single shot, so that the continuity rows are not zero.
  GaitProblem p;
  p.speed = 0.4;
  p.step_length = 1.2;
  p.intervals = GetParam();
  const int segments = 4;
  const Eigen::VectorXd z = RandomStart(p, 777, 1);
  Eigen::VectorXd w(Transcription(p, segments).num_variables());
  w.head(z.size()) = z;
  const GaitTrajectory shot = EvaluateGait(p, z);
  for (int j = 1; j < segments; ++j) {
    const MassState& s = shot.knots[j * p.intervals / segments];
    w.segment<4>(z.size() + 4 * (j - 1)) << s.x + 0.01 * j, s.y - 0.02, s.xdot + 0.03, s.ydot;
  }
  CheckGradient(p, w, segments);
}

TEST_P(GradientTest, EndRefinedGridMatchesCentralDifferences) {
  // On the end-refined grid (T11) tau_s enters every interval with its own weight h_k = w_k tau_s.
  // The end intervals' smoothing width delta ~ 1e-5 makes the smoothed cost's third derivative
  // ~ delta^-2, so the central differences need a step of 2e-7 to stay within the tolerance.
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.6;
  p.intervals = GetParam();
  p.end_refinement = 3;
  const double step = 2e-7;
  CheckGradient(p, WalkingStart(p).z, 1, step);
  CheckGradient(p, RandomStart(p, 4242, 0), 1, step);
  CheckGradient(p, RandomStart(p, 4242, 1), 1, step);
}

TEST_P(GradientTest, OnASlopeMatchesCentralDifferences) {
  // Gravity (-sin G, -cos G) in the stance, the flight's closed form and its tau_s derivatives,
  // uphill and downhill, single and multiple shooting, both grids.
  // The second slope with the muscle-work weights (S2c), whose cost has the stance's energy change.
  for (const double slope : {0.3, -0.45}) {
    GaitProblem p;
    p.speed = 0.6;
    p.step_length = 0.9;
    p.intervals = GetParam();
    p.slope = slope;
    if (slope < 0) {
      p.positive_work_weight = 4;
      p.negative_work_weight = 1 / 1.2;
    }
    CheckGradient(p, RandomStart(p, 99, 0));
    CheckGradient(p, WalkingStart(p).z);
    p.end_refinement = 2;
    CheckGradient(p, RandomStart(p, 99, 1), 1, 2e-7);
    const int segments = 2;
    const Eigen::VectorXd z = RandomStart(p, 99, 2);
    Eigen::VectorXd w(Transcription(p, segments).num_variables());
    w.head(z.size()) = z;
    const MassState s = EvaluateGait(p, z).knots[p.intervals / segments];
    w.tail<4>() << s.x + 0.01, s.y - 0.02, s.xdot + 0.03, s.ydot;
    CheckGradient(p, w, segments, 2e-7);
  }
}

TEST(MultipleShootingTest, OneSegmentIsThePapersTranscription) {
  GaitProblem p;
  p.intervals = 8;
  const Eigen::VectorXd z = RandomStart(p, 3, 0);
  Transcription single(p), segmented(p, 4);
  Eigen::VectorXd w(segmented.num_variables());
  w.head(z.size()) = z;
  const GaitTrajectory shot = EvaluateGait(p, z);
  for (int j = 1; j < 4; ++j) {
    const MassState& s = shot.knots[2 * j];
    w.segment<4>(z.size() + 4 * (j - 1)) << s.x, s.y, s.xdot, s.ydot;
  }
  // With the segment states on the single shot, continuity holds and all else is the same.
  const TranscriptionValues& a = single.Evaluate(z);
  const TranscriptionValues& b = segmented.Evaluate(w);
  EXPECT_NEAR(a.cost, b.cost, 1e-10);
  EXPECT_LT((a.equality - b.equality.head<4>()).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT(b.equality.tail(12).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_LT((a.inequality - b.inequality).cwiseAbs().maxCoeff(), 1e-10);
  EXPECT_THROW(Transcription(p, 3), std::invalid_argument);
}

INSTANTIATE_TEST_SUITE_P(Grids, GradientTest, ::testing::Values(8, 32));

}  // namespace
}  // namespace gaitopt
