// Accuracy of the stance integration against closed forms and the energy balance.
#include <gtest/gtest.h>

#include <cmath>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

using L = DecisionLayout;

// Error allowed over the whole stance; the adaptive stepper runs at 1e-12 per interval.
constexpr double kTolerance = 1e-10;

Eigen::VectorXd Decision(const GaitProblem& p, const MassState& s0, double stance_time,
                         const std::vector<double>& forces) {
  Eigen::VectorXd z(L::size(p.intervals));
  z[L::kX0] = s0.x;
  z[L::kXdot0] = s0.xdot;
  z[L::kY0] = s0.y;
  z[L::kYdot0] = s0.ydot;
  for (int i = 0; i <= p.intervals; ++i) z[L::kForce0 + i] = forces[i];
  z[L::stance_time(p.intervals)] = stance_time;
  return z;
}

GaitProblem Problem(int intervals) {
  GaitProblem p;
  p.speed = 0.8;
  p.step_length = 0.9;
  p.intervals = intervals;
  return p;
}

TEST(StanceTest, ZeroForceIsTheBallisticParabola) {
  const GaitProblem p = Problem(8);
  const MassState s0{-0.3, 0.9, 0.8, 0.4};
  const double stance_time = 0.9;
  const GaitTrajectory g = EvaluateGait(p, Decision(p, s0, stance_time, std::vector<double>(9, 0.0)));
  for (int i = 0; i <= p.intervals; ++i) {
    const double t = g.time[i];
    EXPECT_NEAR(g.knots[i].x, s0.x + s0.xdot * t, kTolerance);
    EXPECT_NEAR(g.knots[i].y, s0.y + s0.ydot * t - 0.5 * t * t, kTolerance);
    EXPECT_NEAR(g.knots[i].xdot, s0.xdot, kTolerance);
    EXPECT_NEAR(g.knots[i].ydot, s0.ydot - t, kTolerance);
  }
  EXPECT_EQ(g.positive_work, 0.0);
  EXPECT_EQ(g.negative_work, 0.0);
}

TEST(StanceTest, VerticalBounceUnderLinearForceIsACubic) {
  // Above the foot (x = 0) eq. (1) is y'' = F(t) - 1; with F linear on each interval y is a cubic,
  // integrated here knot by knot in closed form.
  const GaitProblem p = Problem(6);
  const std::vector<double> forces = {0.0, 3.0, 7.5, 2.0, 4.0, 1.0, 0.5};
  const MassState s0{0.0, 0.95, 0.0, -0.6};
  const double stance_time = 0.6, h = stance_time / p.intervals;
  const GaitTrajectory g = EvaluateGait(p, Decision(p, s0, stance_time, forces));
  double y = s0.y, v = s0.ydot;
  for (int k = 0; k < p.intervals; ++k) {
    const double a = forces[k] - 1.0, slope = (forces[k + 1] - forces[k]) / h;
    y += v * h + 0.5 * a * h * h + slope * h * h * h / 6.0;
    v += a * h + 0.5 * slope * h * h;
    EXPECT_NEAR(g.knots[k + 1].y, y, kTolerance) << "knot " << k + 1;
    EXPECT_NEAR(g.knots[k + 1].ydot, v, kTolerance) << "knot " << k + 1;
    EXPECT_NEAR(g.knots[k + 1].x, 0.0, kTolerance);
  }
}

// A vertical stance above the foot (x = 0) under F = F_0 (1 - t/h) on [0, h]: eq. (1) gives
// y' = v0 + (F_0 - 1) t - F_0 t^2 / (2h), and l' = y', so the leg power F y' is a cubic in t.
// Returns its integral from 0 to t.
double VerticalWork(double force0, double v0, double h, double t) {
  const double f0 = force0, f1 = -force0 / h, c0 = v0, c1 = force0 - 1.0, c2 = -force0 / (2.0 * h);
  const double power[4] = {f0 * c0, f0 * c1 + f1 * c0, f0 * c2 + f1 * c1, f1 * c2};
  double w = 0;
  for (int k = 3; k >= 0; --k) w = (w + power[k] / (k + 1)) * t;
  return w;
}

TEST(StanceTest, WorkIsSplitWhereTheLegStartsToExtendBeforeTheForceVanishes) {
  // A heel-strike spike falls to zero at the first knot while the leg, compressing at first,
  // starts to extend inside the interval: W- and W+ are the integrals of the power before and after
  // the zero t_1 of y'. The power vanishes at the knot itself, so a split that only looks at the
  // sign of the power at step ends sees no sign change and books all the work as negative.
  const GaitProblem p = Problem(2);
  const double force0 = 20.0, v0 = -0.6, stance_time = 0.2, h = stance_time / p.intervals;
  const GaitTrajectory g =
      EvaluateGait(p, Decision(p, {0.0, 0.95, 0.0, v0}, stance_time, {force0, 0.0, 0.0}));
  const double c1 = force0 - 1.0, c2 = -force0 / (2.0 * h);
  const double t1 = (-c1 + std::sqrt(c1 * c1 - 4.0 * c2 * v0)) / (2.0 * c2);
  ASSERT_GT(t1, 0.0);
  ASSERT_LT(t1, h);
  EXPECT_NEAR(g.negative_work, VerticalWork(force0, v0, h, t1), kTolerance);
  EXPECT_NEAR(g.positive_work, VerticalWork(force0, v0, h, h) - VerticalWork(force0, v0, h, t1), kTolerance);
  EXPECT_GT(g.positive_work, 1e-3);
}

TEST(StanceTest, WorkIsSplitAtBothZerosOfTheLegSpeedInsideOneStep) {
  // y' = -(F_0 / 2h)(t - t_1)(t - t_2): the leg extends briefly between t_1 and t_2 and
  // compresses on either side. The motion is a polynomial, so the stepper covers both zeros in one
  // step, where l' has the same sign at both ends: only its extremum (l'' = 0) shows the excursion.
  const GaitProblem p = Problem(2);
  const double t1 = 0.0762, t2 = 0.0822, stance_time = 0.2, h = stance_time / p.intervals;
  const double force0 = 1.0 / (1.0 - (t1 + t2) / (2.0 * h));
  const double v0 = -force0 / (2.0 * h) * t1 * t2;
  const GaitTrajectory g =
      EvaluateGait(p, Decision(p, {0.0, 0.95, 0.0, v0}, stance_time, {force0, 0.0, 0.0}));
  const double extension = VerticalWork(force0, v0, h, t2) - VerticalWork(force0, v0, h, t1);
  ASSERT_GT(extension, 0.0);
  EXPECT_NEAR(g.positive_work, extension, kTolerance);
  EXPECT_NEAR(g.negative_work, VerticalWork(force0, v0, h, h) - extension, kTolerance);
}

TEST(StanceTest, NetLegWorkEqualsTheChangeInMechanicalEnergy) {
  // Work-energy theorem: the leg is the only non-conservative force, so W+ + W- = dE with
  // E = (xdot^2 + ydot^2) / 2 + y. The split of W at zeros of the power must not lose any work.
  for (int index = 0; index < 5; ++index) {
    const GaitProblem p = Problem(16);
    const Eigen::VectorXd z = RandomStart(p, 7, index);
    const GaitTrajectory g = EvaluateGait(p, z);
    const auto energy = [](const MassState& s) { return 0.5 * (s.xdot * s.xdot + s.ydot * s.ydot) + s.y; };
    const double change = energy(g.takeoff) - energy(g.knots.front());
    EXPECT_NEAR(g.positive_work + g.negative_work, change, kTolerance) << "start " << index;
    EXPECT_GE(g.positive_work, 0.0);
    EXPECT_LE(g.negative_work, 0.0);
  }
}

// The ground frame of a slope G (x along the ground, uphill for G > 0) turned into the level world
// frame: X = x cos G - y sin G, Y = x sin G + y cos G.
MassState ToWorld(const MassState& s, double slope) {
  const double c = std::cos(slope), n = std::sin(slope);
  return {c * s.x - n * s.y, n * s.x + c * s.y, c * s.xdot - n * s.ydot, n * s.xdot + c * s.ydot};
}

TEST(StanceTest, ASlopeIsLevelGroundTurnedByItsAngle) {
  // Independent of how gravity enters the slope's equations: the stance on a slope G, from a
  // state in the ground's frame, is the level-ground stance from that state turned into the world
  // frame (the leg force acts along the leg, which the rotation keeps), turned back; the leg work
  // is the same. Uphill and downhill, on random starts.
  for (const double slope : {0.25, -0.4}) {
    GaitProblem tilted = Problem(16);
    tilted.slope = slope;
    const GaitProblem level = Problem(16);
    for (int index = 0; index < 3; ++index) {
      const Eigen::VectorXd z = RandomStart(tilted, 21, index);
      const MassState s0{z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]};
      const MassState w0 = ToWorld(s0, slope);
      Eigen::VectorXd z_world = z;
      z_world[L::kX0] = w0.x;
      z_world[L::kY0] = w0.y;
      z_world[L::kXdot0] = w0.xdot;
      z_world[L::kYdot0] = w0.ydot;
      const GaitTrajectory a = EvaluateGait(tilted, z);
      const GaitTrajectory b = EvaluateGait(level, z_world);
      for (int i = 0; i <= tilted.intervals; ++i) {
        const MassState w = ToWorld(a.knots[i], slope);
        EXPECT_NEAR(w.x, b.knots[i].x, kTolerance) << "G = " << slope << ", knot " << i;
        EXPECT_NEAR(w.y, b.knots[i].y, kTolerance) << "G = " << slope << ", knot " << i;
        EXPECT_NEAR(w.xdot, b.knots[i].xdot, kTolerance) << "G = " << slope << ", knot " << i;
        EXPECT_NEAR(w.ydot, b.knots[i].ydot, kTolerance) << "G = " << slope << ", knot " << i;
      }
      const MassState flight = ToWorld(a.touchdown_next, slope);
      EXPECT_NEAR(flight.x, b.touchdown_next.x, kTolerance) << "G = " << slope;
      EXPECT_NEAR(flight.y, b.touchdown_next.y, kTolerance) << "G = " << slope;
      EXPECT_NEAR(flight.xdot, b.touchdown_next.xdot, kTolerance) << "G = " << slope;
      EXPECT_NEAR(flight.ydot, b.touchdown_next.ydot, kTolerance) << "G = " << slope;
      EXPECT_NEAR(a.positive_work, b.positive_work, kTolerance) << "G = " << slope;
      EXPECT_NEAR(a.negative_work, b.negative_work, kTolerance) << "G = " << slope;
    }
  }
}

TEST(StanceTest, NetLegWorkOnASlopeEqualsTheChangeInMechanicalEnergy) {
  // E = (xdot^2 + ydot^2) / 2 + x sin G + y cos G, the potential of gravity (-sin G, -cos G).
  const double slope = 0.3;
  GaitProblem p = Problem(16);
  p.slope = slope;
  for (int index = 0; index < 3; ++index) {
    const GaitTrajectory g = EvaluateGait(p, RandomStart(p, 8, index));
    const auto energy = [slope](const MassState& s) {
      return 0.5 * (s.xdot * s.xdot + s.ydot * s.ydot) + s.x * std::sin(slope) + s.y * std::cos(slope);
    };
    EXPECT_NEAR(g.positive_work + g.negative_work, energy(g.takeoff) - energy(g.knots.front()), kTolerance);
  }
}

TEST(StanceTest, SensitivityPathAgreesWithTheExactPath) {
  // The transcription integrates the same state with its sensitivities appended; the periodicity
  // residual it reports must be the one the exact trajectory gives, on level ground and on a slope.
  for (const double slope : {0.0, 0.3, -0.3}) {
    GaitProblem p = Problem(16);
    p.slope = slope;
    const Eigen::VectorXd z = RandomStart(p, 3, 0);
    const GaitTrajectory g = EvaluateGait(p, z);
    Transcription t(p);
    const TranscriptionValues& v = t.Evaluate(z);
    EXPECT_NEAR(v.equality[0], g.touchdown_next.x - z[L::kX0] - p.step_length, kTolerance);
    EXPECT_NEAR(v.equality[1], g.touchdown_next.y - z[L::kY0], kTolerance);
    EXPECT_NEAR(v.equality[2], g.touchdown_next.xdot - z[L::kXdot0], kTolerance);
    EXPECT_NEAR(v.equality[3], g.touchdown_next.ydot - z[L::kYdot0], kTolerance);
    for (int i = 0; i <= p.intervals; ++i) EXPECT_NEAR(v.inequality[i], g.leg_length[i] - 1.0, kTolerance);
  }
}

TEST(StanceTest, SmoothingWidthCarriesTheSpeedFactor) {
  // delta / h = c min(1, (V / V_s)^4), and c alone with V_s = 0 (docs/transcription.md, T4).
  GaitProblem p;
  p.smoothing = 0.01;
  p.smoothing_speed = 0.7;
  p.speed = 0.35;
  EXPECT_DOUBLE_EQ(p.smoothing_per_h(), 0.01 / 16);
  p.speed = 0.7;
  EXPECT_DOUBLE_EQ(p.smoothing_per_h(), 0.01);
  p.speed = 1.5;
  EXPECT_DOUBLE_EQ(p.smoothing_per_h(), 0.01);
  p.speed = 0.35;
  p.smoothing_speed = 0;
  EXPECT_DOUBLE_EQ(p.smoothing_per_h(), 0.01);
}

TEST(StanceTest, SmoothedCostBracketsTheExactCost) {
  // s(p) = (p + sqrt(p^2 + delta^2) - delta) / 2 satisfies [p]^+ - delta/2 <= s(p) <= [p]^+, so
  // C - delta tau_s / (2 D) <= C_smooth <= C: at random points, and at a slow walking optimum, whose
  // heel-strike and push-off spikes fall to F = 0 at a knot and whose delta has the speed factor.
  const auto check = [](const GaitProblem& p, const Eigen::VectorXd& z, const std::string& what) {
    const double stance_time = z[L::stance_time(p.intervals)];
    const double delta = p.smoothing_per_h() * stance_time / p.intervals;
    const double exact = EvaluateGait(p, z).cost;
    Transcription t(p);
    const double smooth = t.Evaluate(z).cost;
    EXPECT_LE(smooth, exact + kTolerance) << what;
    EXPECT_GE(smooth, exact - 0.5 * delta * stance_time / p.step_length - kTolerance) << what;
  };
  const GaitProblem p = Problem(16);
  for (int index = 0; index < 3; ++index) check(p, RandomStart(p, 11, index), "random start");
  GaitProblem slow = Problem(16);
  slow.speed = 0.6;
  slow.step_length = 0.1;
  const SolveRecord walk = SolveFrom(slow, WalkingStart(slow).z, SolveOptions());
  ASSERT_EQ(walk.status, SolveStatus::kConverged) << walk.solver_result;
  check(slow, walk.z, "walking optimum");
}

}  // namespace
}  // namespace gaitopt
