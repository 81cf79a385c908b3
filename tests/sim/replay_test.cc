// MuJoCo replays against the optimiser's own integrator and against the optimised gaits.
#include <gtest/gtest.h>

#include <fstream>

#include "sim/sim.h"

namespace gaitopt::sim {
namespace {

using L = DecisionLayout;

// MuJoCo RK4 with knots on step boundaries against Dormand-Prince at 1e-12.
constexpr double kAgreement = 1e-10;

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new Model(Model::DefaultPath()); }
  static void TearDownTestSuite() { delete model_; }

  static ReplayOptions Options(bool floquet = false) {
    ReplayOptions o;
    o.floquet = floquet;
    return o;
  }

  static void ExpectKnotsAgree(const GaitProblem& p, const Eigen::VectorXd& z) {
    const ReplayReport r = Replay(*model_, p, z, Options());
    const GaitTrajectory g = EvaluateGait(p, z);
    ASSERT_EQ(r.stance_knots.size(), g.knots.size());
    for (size_t i = 0; i < g.knots.size(); ++i) {
      EXPECT_NEAR(r.stance_knots[i].x, g.knots[i].x, kAgreement) << "knot " << i;
      EXPECT_NEAR(r.stance_knots[i].y, g.knots[i].y, kAgreement) << "knot " << i;
      EXPECT_NEAR(r.stance_knots[i].xdot, g.knots[i].xdot, kAgreement) << "knot " << i;
      EXPECT_NEAR(r.stance_knots[i].ydot, g.knots[i].ydot, kAgreement) << "knot " << i;
    }
    EXPECT_NEAR(r.steps[0].positive_work, g.positive_work, kAgreement);
    EXPECT_NEAR(r.steps[0].negative_work, g.negative_work, kAgreement);
    EXPECT_EQ(r.warnings, 0);
  }

  static Model* model_;
};
Model* ReplayTest::model_ = nullptr;

TEST_F(ReplayTest, ZeroForceIsTheBallisticParabola) {
  GaitProblem p;
  p.speed = 0.8;
  p.step_length = 0.9;
  p.intervals = 8;
  Eigen::VectorXd z = Eigen::VectorXd::Zero(L::size(8));
  z << -0.3, 0.8, 0.9, 0.4, Eigen::VectorXd::Zero(9), 0.9;
  const ReplayReport r = Replay(*model_, p, z, Options());
  for (size_t i = 0; i < r.stance_knots.size(); ++i) {
    const double t = 0.9 * i / 8;
    EXPECT_NEAR(r.stance_knots[i].x, -0.3 + 0.8 * t, kAgreement);
    EXPECT_NEAR(r.stance_knots[i].y, 0.9 + 0.4 * t - 0.5 * t * t, kAgreement);
    EXPECT_NEAR(r.stance_knots[i].ydot, 0.4 - t, kAgreement);
  }
  // And the flight: the whole step is one parabola.
  const double t = p.step_time();
  EXPECT_NEAR(r.steps[0].next_touchdown.x + p.step_length, -0.3 + 0.8 * t, kAgreement);
  EXPECT_NEAR(r.steps[0].next_touchdown.y, 0.9 + 0.4 * t - 0.5 * t * t, kAgreement);
}

TEST_F(ReplayTest, RandomPiecewiseLinearForcesAgreeWithTheOptimizerIntegrator) {
  for (int index = 0; index < 4; ++index) {
    GaitProblem p;
    p.speed = 0.7;
    p.step_length = 0.8;
    p.intervals = index % 2 ? 8 : 16;
    p.end_refinement = index / 2 ? 3 : 0;  // the even grid and the end-refined one (T11)
    ExpectKnotsAgree(p, RandomStart(p, 99, index));
  }
}

// Optimised gaits at the three canonical points, N = 8 and 16 (small N is enough for the replay).
struct Canonical {
  double speed, step;
  GaitLabel label;
};

class OptimisedReplayTest : public ReplayTest, public ::testing::WithParamInterface<Canonical> {};

TEST_P(OptimisedReplayTest, IsPeriodicWithTheSameCostAndDetectsAPerturbedForce) {
  GaitProblem p;
  p.speed = GetParam().speed;
  p.step_length = GetParam().step;
  SolveOptions o;
  o.intervals = {8, 16};
  o.starts = 2;
  const OptimizeResult opt = Optimize(p, o);
  ASSERT_EQ(opt.status, SolveStatus::kConverged);
  ASSERT_EQ(opt.features.label, GetParam().label);

  const ReplayReport r = Replay(*model_, opt.problem, opt.z, Options(true));
  EXPECT_LE(r.periodicity_residual, 1e-8);
  EXPECT_NEAR(r.cost_mujoco / r.cost_optimizer, 1.0, 1e-6);
  EXPECT_LE(r.max_leg_length, 1.0 + 1e-8);
  EXPECT_GE(r.min_leg_force, -1e-12);
  ASSERT_EQ(r.floquet_multipliers.size(), 4u);
  EXPECT_NEAR(std::abs(r.floquet_multipliers[0] - 1.0), 0.0, 1e-5);  // free horizontal position

  Eigen::VectorXd perturbed = opt.z;
  perturbed.segment(L::kForce0, opt.problem.intervals + 1) *= 1.01;
  const ReplayReport bad = Replay(*model_, opt.problem, perturbed, Options());
  EXPECT_GT(bad.periodicity_residual, 1e-4);
}

INSTANTIATE_TEST_SUITE_P(Gaits, OptimisedReplayTest,
                         ::testing::Values(Canonical{0.5, 0.5, GaitLabel::kWalking},
                                           Canonical{0.7, 1.0, GaitLabel::kPendularRunning},
                                           Canonical{1.5, 0.5, GaitLabel::kImpulsiveRunning}));

TEST(ModelTest, RefusesMissingAndMalformedModels) {
  EXPECT_THROW(Model("/nonexistent/model.xml"), std::runtime_error);
  const std::string bad = ::testing::TempDir() + "malformed.xml";
  std::ofstream(bad) << "<mujoco><worldbody><body></mujoco>";
  EXPECT_THROW(Model{bad}, std::runtime_error);
  const std::string wrong = ::testing::TempDir() + "no_leg.xml";
  std::ofstream(wrong) << "<mujoco><worldbody><body><joint name='x' type='slide'/><geom size='0.1'/></body>"
                          "</worldbody></mujoco>";
  try {
    Model m(wrong);
    FAIL() << "a model without the leg was accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("no joint named 'y'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace gaitopt::sim
