// The muscle's work with a tendon in series (GaitProblem::tendon_stiffness): the mass moves as with
// the rigid leg, the muscle's power is F (l' + F'/k), and the force's jumps at touchdown and
// liftoff load and unload the spring through the muscle.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {
namespace {

using L = DecisionLayout;

GaitProblem Problem(double tendon_stiffness) {
  GaitProblem p;
  p.speed = 0.8;
  p.step_length = 0.9;
  p.intervals = 16;
  p.tendon_stiffness = tendon_stiffness;
  return p;
}

// An independent quadrature of the muscle's work over the stance of z: classic RK4 with 4000
// fixed steps per interval (no step control, no root finding), the power F (l' + F'/k) sampled at
// every step end and its positive and negative parts summed by the trapezoid rule, plus the jumps.
std::pair<double, double> QuadratureMuscleWork(const GaitProblem& p, const Eigen::VectorXd& z) {
  constexpr int kSteps = 4000;
  const double k = p.tendon_stiffness, tau = z[L::stance_time(p.intervals)];
  double u[4] = {z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]};
  double positive = 0, negative = 0;
  for (int i = 0; i < p.intervals; ++i) {
    const double h = tau * (p.knot_fraction(i + 1) - p.knot_fraction(i));
    const double fa = z[L::kForce0 + i], fb = z[L::kForce0 + i + 1], slope = (fb - fa) / h;
    const auto force = [&](double t) { return fa + slope * t; };
    const auto rhs = [&](double t, const double* s, double* d) {
      const double l = std::hypot(s[0], s[1]);
      d[0] = s[2];
      d[1] = s[3];
      d[2] = force(t) * s[0] / l;
      d[3] = -1 + force(t) * s[1] / l;
    };
    const auto power = [&](double t, const double* s) {
      return force(t) * ((s[0] * s[2] + s[1] * s[3]) / std::hypot(s[0], s[1]) + slope / k);
    };
    const double dt = h / kSteps;
    double before = power(0, u);
    for (int j = 0; j < kSteps; ++j) {
      const double t = j * dt;
      double k1[4], k2[4], k3[4], k4[4], s[4];
      rhs(t, u, k1);
      for (int c = 0; c < 4; ++c) s[c] = u[c] + 0.5 * dt * k1[c];
      rhs(t + 0.5 * dt, s, k2);
      for (int c = 0; c < 4; ++c) s[c] = u[c] + 0.5 * dt * k2[c];
      rhs(t + 0.5 * dt, s, k3);
      for (int c = 0; c < 4; ++c) s[c] = u[c] + dt * k3[c];
      rhs(t + dt, s, k4);
      for (int c = 0; c < 4; ++c) u[c] += dt / 6 * (k1[c] + 2 * k2[c] + 2 * k3[c] + k4[c]);
      const double after = power(t + dt, u);
      positive += 0.5 * dt * (std::max(before, 0.0) + std::max(after, 0.0));
      negative += 0.5 * dt * (std::min(before, 0.0) + std::min(after, 0.0));
      before = after;
    }
  }
  const double f0 = z[L::kForce0], fn = z[L::kForce0 + p.intervals];
  return {positive + f0 * f0 / (2 * k), negative - fn * fn / (2 * k)};
}

TEST(TendonTest, ARigidTendonIsTheLegItself) {
  const GaitProblem p = Problem(std::numeric_limits<double>::infinity());
  const GaitTrajectory g = EvaluateGait(p, WalkingStart(p).z);
  EXPECT_EQ(g.muscle_positive_work, g.positive_work);
  EXPECT_EQ(g.muscle_negative_work, g.negative_work);
}

TEST(TendonTest, TheMusclesNetWorkIsTheLegsAndTheMotionIsUnchanged) {
  // The spring starts and ends the step unloaded: the muscle's net work over the stance, jumps
  // included, is the leg's, 1e-10; and the knot states are the rigid leg's, bit for bit.
  for (const double k : {2.0, 16.0, 200.0}) {
    for (int index = 0; index < 3; ++index) {
      const GaitProblem p = Problem(k);
      const Eigen::VectorXd z = RandomStart(p, 11, index);
      const GaitTrajectory g = EvaluateGait(p, z);
      const GaitTrajectory rigid = EvaluateGait(Problem(std::numeric_limits<double>::infinity()), z);
      EXPECT_NEAR(g.muscle_positive_work + g.muscle_negative_work, g.positive_work + g.negative_work, 1e-10)
          << "k = " << k << ", start " << index;
      EXPECT_GE(g.muscle_positive_work, 0.0);
      EXPECT_LE(g.muscle_negative_work, 0.0);
      EXPECT_EQ(g.takeoff.ydot, rigid.takeoff.ydot);
      EXPECT_EQ(g.positive_work, rigid.positive_work);
    }
  }
}

TEST(TendonTest, TheMusclesWorkMatchesAnIndependentQuadrature) {
  // The exact split at the zeros of F (l' + F'/k) against RK4 and the trapezoid rule on 64000
  // samples: their difference is the trapezoid's at the kinks, O(dt^2), below 1e-6 of the work.
  for (const double k : {4.0, 30.0}) {
    for (int index = 0; index < 2; ++index) {
      const GaitProblem p = Problem(k);
      const Eigen::VectorXd z = RandomStart(p, 5, index);
      const GaitTrajectory g = EvaluateGait(p, z);
      const auto [positive, negative] = QuadratureMuscleWork(p, z);
      const double scale = std::max(1.0, g.muscle_positive_work);
      EXPECT_NEAR(g.muscle_positive_work, positive, 1e-6 * scale) << "k = " << k << ", start " << index;
      EXPECT_NEAR(g.muscle_negative_work, negative, 1e-6 * scale) << "k = " << k << ", start " << index;
    }
  }
}

TEST(TendonTest, AStiffTendonApproachesTheRigidLeg) {
  // The spring's terms are O(F^2/k): at k = 1e6 the works are the rigid leg's to 1e-4 of the largest
  // F^2 over the stance, and a thousand times closer at k = 1e9.
  const GaitProblem rigid = Problem(std::numeric_limits<double>::infinity());
  const Eigen::VectorXd z = RandomStart(rigid, 3, 0);
  const GaitTrajectory leg = EvaluateGait(rigid, z);
  double peak = 0;
  for (const double f : leg.leg_force) peak = std::max(peak, f * f);
  for (const double k : {1e6, 1e9}) {
    const GaitTrajectory g = EvaluateGait(Problem(k), z);
    EXPECT_NEAR(g.muscle_positive_work, leg.positive_work, 1e2 * peak / k) << "k = " << k;
    EXPECT_NEAR(g.muscle_negative_work, leg.negative_work, 1e2 * peak / k) << "k = " << k;
  }
}

TEST(TendonTest, ABadStiffnessIsRefused) {
  for (const double k : {0.0, -3.0, std::nan("")}) {
    EXPECT_THROW(EvaluateGait(Problem(k), WalkingStart(Problem(10)).z), std::invalid_argument) << k;
  }
}

}  // namespace
}  // namespace gaitopt
