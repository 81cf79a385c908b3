// MuJoCo replays against the optimiser's own integrator and against the optimised gaits.
#include <gtest/gtest.h>

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <atomic>
#include <chrono>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "sim/sim.h"

namespace gaitopt::sim {
namespace {

using L = DecisionLayout;

// MuJoCo RK4 with knots on step boundaries against Dormand-Prince at 1e-12.
constexpr double kAgreement = 1e-10;

// The optimised gait at (V, D) on the grids `intervals` (end refinement m), from two starts: few,
// since the replay checks the gait it is given, not the optimiser.
OptimizeResult SolveGait(double speed, double step, std::vector<int> intervals, int end_refinement = 0) {
  GaitProblem p;
  p.speed = speed;
  p.step_length = step;
  p.end_refinement = end_refinement;
  SolveOptions o;
  o.intervals = std::move(intervals);
  o.starts = 2;
  return Optimize(p, o);
}

class ReplayTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = new Model(Model::DefaultPath()); }
  static void TearDownTestSuite() { delete model_; }

  static ReplayOptions Options(bool floquet = false) {
    ReplayOptions o;
    o.floquet = floquet;
    return o;
  }

  // The work's split at a zero of the power is accurate to the replay's split_tolerance (1e-8 of
  // the work), not to the integration's: `split_tolerance` for the parts; their sum, which the
  // split does not touch, to kAgreement.
  static void ExpectKnotsAgree(const GaitProblem& p, const Eigen::VectorXd& z,
                               double split_tolerance = kAgreement) {
    const ReplayReport r = Replay(*model_, p, z, Options());
    const GaitTrajectory g = EvaluateGait(p, z);
    ASSERT_EQ(r.stance_knots.size(), g.knots.size());
    for (size_t i = 0; i < g.knots.size(); ++i) {
      EXPECT_NEAR(r.stance_knots[i].x, g.knots[i].x, kAgreement) << "knot " << i;
      EXPECT_NEAR(r.stance_knots[i].y, g.knots[i].y, kAgreement) << "knot " << i;
      EXPECT_NEAR(r.stance_knots[i].xdot, g.knots[i].xdot, kAgreement) << "knot " << i;
      EXPECT_NEAR(r.stance_knots[i].ydot, g.knots[i].ydot, kAgreement) << "knot " << i;
    }
    EXPECT_NEAR(r.steps[0].positive_work, g.positive_work, split_tolerance);
    EXPECT_NEAR(r.steps[0].negative_work, g.negative_work, split_tolerance);
    EXPECT_NEAR(r.steps[0].positive_work + r.steps[0].negative_work, g.positive_work + g.negative_work,
                kAgreement);
    EXPECT_EQ(r.mujoco_warnings, 0);
  }

  // A stance with no leg force at (V, D) = (0.8, 0.9), N = 8: the mass flies on one parabola from
  // (x, y, xdot, ydot) = (-0.3, 0.9, 0.8, 0.4), stance time 0.9.
  static std::pair<GaitProblem, Eigen::VectorXd> Ballistic() {
    GaitProblem p;
    p.speed = 0.8;
    p.step_length = 0.9;
    p.intervals = 8;
    Eigen::VectorXd z = Eigen::VectorXd::Zero(L::size(8));
    z << -0.3, 0.8, 0.9, 0.4, Eigen::VectorXd::Zero(9), 0.9;
    return {p, z};
  }

  static Model* model_;
};
Model* ReplayTest::model_ = nullptr;

TEST_F(ReplayTest, ZeroForceIsTheBallisticParabola) {
  const auto [p, z] = Ballistic();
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

// ReplayOptions::stop and SampleGait's stop (the Python package's Ctrl-C): a replay of 20000 gait
// steps (about a minute) set to stop from another thread after 0.1 s ends with Interrupted before
// its next step; a flag already set stops both before the first; a flag left clear changes nothing.
TEST_F(ReplayTest, TheStopFlagEndsAReplayWithInterrupted) {
  const auto [p, z] = Ballistic();
  std::atomic<bool> stop{false};
  ReplayOptions o = Options();
  o.stop = &stop;
  const ReplayReport unstopped = Replay(*model_, p, z, o);
  EXPECT_EQ(unstopped.stance_knots.size(), 9u);
  EXPECT_EQ(SampleGait(*model_, p, z, 2, 1e-3, &stop).size(), SampleGait(*model_, p, z, 2, 1e-3).size());
  o.steps = 20000;
  const auto t0 = std::chrono::steady_clock::now();
  std::thread setter([&] {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    stop = true;
  });
  EXPECT_THROW(Replay(*model_, p, z, o), Interrupted);
  setter.join();
  // Well before the 20000 steps (a loose bound: this is not a timing test).
  EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count(), 20.0);
  EXPECT_THROW(Replay(*model_, p, z, o), Interrupted);
  EXPECT_THROW(SampleGait(*model_, p, z, 2, 1e-3, &stop), Interrupted);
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

TEST_F(ReplayTest, WithASeriesTendonMuJoCosMuscleWorkIsTheOptimizers) {
  // The same random forces with tendons of k = 2, 8 and 50 (docs/tendon.md): MuJoCo's muscle works,
  // from its own leg speed and the actuator's rate F', split by the Hermite rule, with the spring's
  // loading at touchdown and unloading at liftoff, against EvaluateGait's exact split of
  // F (l' + F'/k); their sum is the leg's net work (the spring starts and ends unloaded), and the
  // cost is the muscle's.
  for (const double k : {2.0, 8.0, 50.0}) {
    GaitProblem p;
    p.speed = 0.7;
    p.step_length = 0.8;
    p.intervals = 16;
    p.end_refinement = 2;
    p.tendon_stiffness = k;
    const Eigen::VectorXd z = RandomStart(p, 7, static_cast<int>(k));
    ASSERT_GT(z[L::kForce0], 0.05);
    const ReplayReport r = Replay(*model_, p, z, Options());
    const GaitTrajectory g = EvaluateGait(p, z);
    const StepReport& s = r.steps[0];
    EXPECT_NEAR(s.muscle_positive_work, g.muscle_positive_work, kAgreement) << "k = " << k;
    EXPECT_NEAR(s.muscle_negative_work, g.muscle_negative_work, kAgreement) << "k = " << k;
    EXPECT_NEAR(s.muscle_positive_work + s.muscle_negative_work, s.positive_work + s.negative_work, 1e-12);
    EXPECT_NEAR(s.positive_work, g.positive_work, kAgreement) << "k = " << k;
    EXPECT_GT(std::abs(s.muscle_positive_work - s.positive_work), 1e-3) << "k = " << k;
    EXPECT_DOUBLE_EQ(r.cost_mujoco, s.muscle_positive_work / p.step_length);
    EXPECT_LT(r.muscle_net_work_residual, 1e-12);
  }
}

TEST_F(ReplayTest, OnASlopeRandomForcesAgreeWithTheOptimizerIntegratorAndGravityIsRestored) {
  // MuJoCo in the ground's frame with gravity (-sin G, 0, -cos G), against the optimizer's
  // integrator (itself checked against level ground turned by G), uphill and downhill; the slope's
  // gravity is the replay's own copy of the model's, so a level replay after it agrees with level
  // ground.
  for (const double slope : {0.3, -0.35}) {
    GaitProblem p;
    p.speed = 0.7;
    p.step_length = 0.8;
    p.intervals = 16;
    p.end_refinement = 2;
    p.slope = slope;
    const Eigen::VectorXd z = RandomStart(p, 5, slope > 0 ? 0 : 1);
    ExpectKnotsAgree(p, z, 1e-8);
    p.slope = 0;
    ExpectKnotsAgree(p, z, 1e-8);
  }
}

TEST_F(ReplayTest, OptimisedGaitsOnASlopeMeetBothAgreementsAndLiftTheMassBySinG) {
  // Uphill (0.5, 0.5, 0.1), whose optimum does exactly the lift D sin G with no negative work; its
  // mirror downhill, a passive walk (C = 0); and (0.7, 1.0, -0.05), pendular running downhill with
  // both works. MuJoCo's net leg work per step is D sin G (S2a) to the work agreement.
  const struct {
    double speed, step, slope;
  } cases[] = {{0.5, 0.5, 0.1}, {0.5, 0.5, -0.1}, {0.7, 1.0, -0.05}};
  for (const auto& c : cases) {
    GaitProblem p;
    p.speed = c.speed;
    p.step_length = c.step;
    p.end_refinement = 2;
    p.slope = c.slope;
    SolveOptions o;
    o.intervals = {8, 16};
    o.starts = 2;
    const OptimizeResult opt = Optimize(p, o);
    ASSERT_EQ(opt.status, SolveStatus::kConverged) << "G = " << c.slope;
    const ReplayReport r = Replay(*model_, opt.problem, opt.z, Options(true));
    EXPECT_LE(r.work_relative_error, kWorkAgreement) << "G = " << c.slope;
    EXPECT_LE(r.periodicity_residual, kPeriodicityAgreement) << "G = " << c.slope;
    EXPECT_NEAR(r.net_work, c.step * std::sin(c.slope), 1e-9) << "G = " << c.slope;
    EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
  }
}

// Optimised gaits at the three canonical points, N = 8 and 16 (small N is enough for the replay).
struct Canonical {
  double speed, step;
  GaitLabel label;
};

class OptimisedReplayTest : public ReplayTest, public ::testing::WithParamInterface<Canonical> {};

TEST_P(OptimisedReplayTest, IsPeriodicWithTheSameCostAndDetectsAPerturbedForce) {
  const OptimizeResult opt = SolveGait(GetParam().speed, GetParam().step, {8, 16});
  ASSERT_EQ(opt.status, SolveStatus::kConverged);
  ASSERT_EQ(opt.features.label, GetParam().label);

  const ReplayReport r = Replay(*model_, opt.problem, opt.z, Options(true));
  EXPECT_LE(r.periodicity_residual, 1e-8);
  EXPECT_NEAR(r.cost_mujoco / r.cost_optimizer, 1.0, 1e-6);
  EXPECT_LE(r.max_leg_length, 1.0 + 1e-8);
  EXPECT_GE(r.min_leg_force, -1e-12);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();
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

// The step-to-step map's Jacobian from the optimizer's own integrator (EvaluateGait: Dormand-Prince
// stance, closed-form flight), independent of MuJoCo: central differences of the touchdown state on
// the same section and coordinates as sim (x absolute, foot at x - X0). Shifting x shifts the whole
// step, so the first column is e_x exactly; the others perturb Y0, Xdot0, Ydot0 of z.
Eigen::Matrix4d OptimizerMonodromy(const GaitProblem& p, const Eigen::VectorXd& z) {
  constexpr double kStep = 1e-6;
  const auto next = [&](const Eigen::VectorXd& zz) {
    const GaitTrajectory g = EvaluateGait(p, zz);
    // Absolute x of the next touchdown with the foot at x0 - X0 = 0 for x0 = X0.
    return Eigen::Vector4d(g.touchdown_next.x, g.touchdown_next.y, g.touchdown_next.xdot,
                           g.touchdown_next.ydot);
  };
  Eigen::Matrix4d j = Eigen::Matrix4d::Zero();
  j(0, 0) = 1;
  constexpr int kColumn[4] = {-1, L::kY0, L::kXdot0, L::kYdot0};  // s = (x, y, xdot, ydot)
  for (int c = 1; c < 4; ++c) {
    Eigen::VectorXd plus = z, minus = z;
    plus[kColumn[c]] += kStep;
    minus[kColumn[c]] -= kStep;
    j.col(c) = (next(plus) - next(minus)) / (2 * kStep);
  }
  return j;
}

// Moduli of the non-trivial eigenvalues (the one nearest 1 removed), in decreasing order.
std::vector<double> NonTrivialModuli(const Eigen::Matrix4d& j) {
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(j);
  std::vector<std::complex<double>> mu(eig.eigenvalues().data(), eig.eigenvalues().data() + 4);
  mu.erase(std::min_element(mu.begin(), mu.end(),
                            [](auto a, auto b) { return std::abs(a - 1.0) < std::abs(b - 1.0); }));
  std::vector<double> moduli;
  for (const auto& m : mu) moduli.push_back(std::abs(m));
  std::sort(moduli.rbegin(), moduli.rend());
  return moduli;
}

// A spread of optimised gaits over the map: all three types, N = 8, 16 and 32, short and long steps,
// the default end-refined grid and the even one, each replayed at the default options.
struct Spread {
  double speed, step;
  std::vector<int> intervals;
  int end_refinement;
  GaitLabel label;
  std::vector<double> multipliers;  // the README's non-trivial |multipliers|, if quoted (empty: none)
};

std::ostream& operator<<(std::ostream& os, const Spread& s) {
  return os << "(" << s.speed << ", " << s.step << ") N = " << s.intervals.back()
            << " m = " << s.end_refinement;
}

class SpreadReplayTest : public ReplayTest, public ::testing::WithParamInterface<Spread> {};

// Both agreements of sim.h at the default options on every gait, no warning, and the monodromy
// against the optimizer's integrator: entries to 1e-6 (central differences with step 1e-6 of two
// integrators accurate to ~1e-12; 1e-9 to 3e-8 measured), the non-trivial |multipliers| to 1e-5 (the
// impulsive run's three lie within 2e-4 of each other, which amplifies an entry's error), and the
// README's quoted values to 2e-3.
TEST_P(SpreadReplayTest, MeetsBothAgreementsAndItsMonodromyMatchesTheOptimizers) {
  const Spread& g = GetParam();
  const OptimizeResult opt = SolveGait(g.speed, g.step, g.intervals, g.end_refinement);
  ASSERT_EQ(opt.status, SolveStatus::kConverged);
  ASSERT_EQ(opt.features.label, g.label);
  ASSERT_TRUE(opt.segment_starts.empty());

  const ReplayReport r = Replay(*model_, opt.problem, opt.z, ReplayOptions());
  EXPECT_LE(r.work_relative_error, kWorkAgreement);
  EXPECT_LE(r.periodicity_residual, kPeriodicityAgreement);
  EXPECT_TRUE(r.warnings.empty()) << r.warnings.front();

  const Eigen::Matrix4d independent = OptimizerMonodromy(opt.problem, opt.z);
  EXPECT_LE((r.monodromy - independent).cwiseAbs().maxCoeff(), 1e-6) << "MuJoCo\n"
                                                                     << r.monodromy << "\noptimizer\n"
                                                                     << independent;
  const std::vector<double> mujoco = NonTrivialModuli(r.monodromy), optimizer = NonTrivialModuli(independent);
  ASSERT_EQ(r.floquet_multipliers.size(), 4u);
  EXPECT_NEAR(std::abs(r.floquet_multipliers[0] - 1.0), 0.0, 1e-6);  // free horizontal position
  EXPECT_DOUBLE_EQ(r.growth_per_step, mujoco[0]);
  for (int i = 0; i < 3; ++i) {
    EXPECT_NEAR(mujoco[i], optimizer[i], 1e-5) << "multiplier " << i + 1;
    EXPECT_NEAR(std::abs(r.floquet_multipliers[i + 1]), mujoco[i], 1e-12);
    if (!g.multipliers.empty()) {
      EXPECT_NEAR(mujoco[i], g.multipliers[i], 2e-3) << "multiplier " << i + 1;
    }
  }
  const Stability expected = mujoco[0] > 1 + 1e-3 ? Stability::kUnstable : Stability::kNeutral;
  EXPECT_EQ(r.stability, expected);
}

const std::vector<int> kDefaultGrids = {8, 16, 32};
INSTANTIATE_TEST_SUITE_P(
    Map, SpreadReplayTest,
    ::testing::Values(
        // The canonical gaits as `gaitopt optimize` finds them by default, with the README's multipliers.
        Spread{0.5, 0.5, kDefaultGrids, 2, GaitLabel::kWalking, {1.531, 1.195, 0.837}},
        Spread{0.7, 1.0, kDefaultGrids, 2, GaitLabel::kPendularRunning, {1.809, 1.689, 0.617}},
        Spread{1.5, 0.5, kDefaultGrids, 2, GaitLabel::kImpulsiveRunning, {1.000, 1.000, 1.000}},
        // The cases (work error 6e-6 to 8e-5 at a fixed step), and short and long steps.
        Spread{0.9, 0.5, {8, 16}, 2, GaitLabel::kPendularRunning, {}},
        Spread{1.0, 1.5, kDefaultGrids, 2, GaitLabel::kPendularRunning, {}},
        Spread{1.5, 0.5, {16}, 2, GaitLabel::kImpulsiveRunning, {}},
        Spread{2.0, 1.2, {8}, 0, GaitLabel::kImpulsiveRunning, {}},
        Spread{0.3, 0.4, {8}, 0, GaitLabel::kWalking, {}},
        Spread{0.3, 1.0, {8, 16}, 0, GaitLabel::kWalking, {}},
        Spread{0.6, 1.2, {8, 16}, 2, GaitLabel::kPendularRunning, {}}));

// An open-loop unstable walk (largest multiplier ~2.9): a long replay leaves the periodic orbit and
// then the model, and says at which step; a short one says nothing.
TEST_F(ReplayTest, LongReplayOfAnUnstableWalkWarnsAtTheStepWhereItDiverges) {
  const OptimizeResult opt = SolveGait(0.4, 0.7, {8, 16});
  ASSERT_EQ(opt.status, SolveStatus::kConverged);
  ASSERT_EQ(opt.features.label, GaitLabel::kWalking);

  ReplayOptions options;
  options.steps = 2;
  const ReplayReport short_replay = Replay(*model_, opt.problem, opt.z, options);
  EXPECT_TRUE(short_replay.warnings.empty()) << short_replay.warnings.front();
  EXPECT_EQ(short_replay.stability, Stability::kUnstable);
  EXPECT_GT(short_replay.growth_per_step, 2.5);

  options.steps = 40;
  const ReplayReport r = Replay(*model_, opt.problem, opt.z, options);
  ASSERT_FALSE(r.warnings.empty());
  const auto divergence = std::find_if(r.warnings.begin(), r.warnings.end(), [](const std::string& w) {
    return w.find("departs from the periodic orbit") != std::string::npos;
  });
  ASSERT_NE(divergence, r.warnings.end());
  const int step = std::stoi(divergence->substr(divergence->find("step ") + 5));
  ASSERT_GE(step, 3);
  ASSERT_LE(step, 40);
  // The named step is the first whose touchdown lies farther than the tolerance from the orbit.
  const auto deviation = [&](int k) {
    const MassState& s = r.steps[k - 1].touchdown;
    return std::max({std::abs(s.y - opt.z[L::kY0]), std::abs(s.xdot - opt.z[L::kXdot0]),
                     std::abs(s.ydot - opt.z[L::kYdot0])});
  };
  EXPECT_GT(deviation(step), options.divergence_tolerance);
  EXPECT_LE(deviation(step - 1), options.divergence_tolerance);
  // It grows by the largest multiplier per step (the linear regime, before it leaves the model).
  EXPECT_NEAR(deviation(step - 1) / deviation(step - 2), r.growth_per_step, 0.1 * r.growth_per_step);
  // The replay goes on to leave the model: the leg longer than 1 and the mass below the ground.
  for (const char* what : {"longer than l_max", "below the ground"}) {
    EXPECT_TRUE(std::any_of(r.warnings.begin(), r.warnings.end(), [&](const std::string& w) {
      return w.find(what) != std::string::npos;
    })) << what;
  }
  for (const std::string& w : r.warnings) EXPECT_EQ(w.rfind("step ", 0), 0u) << w;
  // A replay that ends just before that step still sees the arrival at it: the same warning.
  options.steps = step - 1;
  const ReplayReport shorter = Replay(*model_, opt.problem, opt.z, options);
  EXPECT_TRUE(std::any_of(shorter.warnings.begin(), shorter.warnings.end(), [&](const std::string& w) {
    return w.rfind("step " + std::to_string(step) + ": the touchdown state departs", 0) == 0;
  }));
}

// A requested step too coarse for the tolerance says so (the walk's work error is 1.2e-6 at 0.03).
TEST_F(ReplayTest, ACoarseTimestepThatMissesTheAgreementWarns) {
  const OptimizeResult opt = SolveGait(0.5, 0.5, {8, 16}, 2);
  ASSERT_EQ(opt.status, SolveStatus::kConverged);
  ReplayOptions options;
  options.floquet = false;
  options.timestep = 0.1;
  const ReplayReport coarse = Replay(*model_, opt.problem, opt.z, options);
  ASSERT_TRUE(coarse.work_relative_error > kWorkAgreement ||
              coarse.periodicity_residual > kPeriodicityAgreement);
  ASSERT_FALSE(coarse.warnings.empty());
  EXPECT_NE(coarse.warnings.front().find("timestep 0.1 is too coarse"), std::string::npos)
      << coarse.warnings.front();
}

}  // namespace
}  // namespace gaitopt::sim
