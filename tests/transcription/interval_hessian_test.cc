// The exact interval Hessian (the adjoint pass) against central differences of the exact interval
// gradients of model/stance.cc, an independent code path for the first derivatives, and against
// the forward second-order sensitivities, an independent exact method.
#include "transcription/interval_hessian.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <string>

#include "optimize/optimize.h"
#include "tests/transcription/finite_differences.h"
#include "transcription/multiple_shooting.h"

namespace gaitopt {
namespace {

namespace ih = interval_hessian;

// One interval: its parameters and start, and a share of the Lagrangian to differentiate.
struct IntervalCase {
  stance::IntervalParams params;
  std::array<double, 4> u0{};
  double cost_weight = 0;
  std::array<double, 4> lambda{};
};

// Local variables v = (u0, F_a, F_b, h) of a case, and back.
Eigen::VectorXd Variables(const IntervalCase& c) {
  Eigen::VectorXd v(7);
  v << c.u0[0], c.u0[1], c.u0[2], c.u0[3], c.params.force_a, c.params.force_b, c.params.h;
  return v;
}

IntervalCase WithVariables(IntervalCase c, const Eigen::VectorXd& v) {
  for (int i = 0; i < 4; ++i) c.u0[i] = v[i];
  c.params.force_a = v[4];
  c.params.force_b = v[5];
  c.params.h = v[6];
  c.params.delta = c.params.delta_per_h * v[6];  // delta = c h moves with h (T4)
  return c;
}

// The exact gradient over v of cost_weight w(1) + lambda^T u(1), by stance.cc's first-order
// sensitivities (T5, T6).
Eigen::VectorXd StanceGradient(const IntervalCase& c) {
  stance::SensitivityState y{};
  for (int i = 0; i < 4; ++i) y[i] = c.u0[i];
  stance::IntegrateWithSensitivities(c.params, y);
  Eigen::VectorXd g(7);
  for (int j = 0; j < 7; ++j) {
    g[j] = c.cost_weight * y[5 + 4 * stance::kColumns + j];
    for (int i = 0; i < 4; ++i) g[j] += c.lambda[i] * y[5 + 4 * j + i];
  }
  return g;
}

// The production Hessian: the adjoint pass from stance.cc's first-order integration.
Eigen::MatrixXd ExactHessian(const IntervalCase& c) {
  stance::SensitivityState forward{};
  for (int i = 0; i < 4; ++i) forward[i] = c.u0[i];
  stance::IntegrateWithSensitivities(c.params, forward);
  return ih::LagrangianHessian(c.params, forward, c.cost_weight, c.lambda.data());
}

// Central differences of StanceGradient, symmetrised. Step 1e-5 (1 + |v_j|): the gradients are
// integrated to 1e-9, so their noise is up to ~1e-4 of an entry; truncation is ~1e-10.
Eigen::MatrixXd DifferencedHessian(const IntervalCase& c, double step = 1e-5) {
  const Eigen::VectorXd v = Variables(c);
  const Eigen::MatrixXd fd = testing::CentralDifferences(
      [&c](const Eigen::VectorXd& x) { return StanceGradient(WithVariables(c, x)); }, v,
      [&v, step](Eigen::Index j) { return step * (1 + std::abs(v[j])); });
  return 0.5 * (fd + fd.transpose());
}

// Every interval of an N = 8 grid at a perturbed walking start with a flight of a tenth of the
// step period, random multipliers and cost weight sigma / D with sigma = 1000 (IPOPT's
// obj_scaling_factor). With `compliance` 1/k > 0 the work is a series tendon's muscle's (T13).
std::vector<IntervalCase> GridCases(int end_refinement, double compliance = 0) {
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.6;
  p.intervals = 8;
  p.end_refinement = end_refinement;
  Eigen::VectorXd z = WalkingStart(p).z;
  z[DecisionLayout::stance_time(p.intervals)] = 0.9 * p.step_time();
  Eigen::VectorXd w = ToMultipleShooting(p, z);
  std::mt19937 rng(17 + end_refinement);
  std::uniform_real_distribution<double> noise(-1, 1);
  std::vector<IntervalCase> cases;
  const double tau_s = w[ShootingLayout::stance_time(p.intervals)];
  for (int k = 0; k < p.intervals; ++k) {
    IntervalCase c;
    c.params.delta_per_h = p.smoothing_per_h();
    c.params.h = (p.knot_fraction(k + 1) - p.knot_fraction(k)) * tau_s;
    c.params.delta = c.params.delta_per_h * c.params.h;
    c.params.inverse_stiffness = compliance;
    c.params.force_a = w[ShootingLayout::force(k)] + 0.1 * noise(rng);
    c.params.force_b = w[ShootingLayout::force(k + 1)] + 0.1 * noise(rng);
    for (int i = 0; i < 4; ++i) c.u0[i] = w[ShootingLayout::state(k) + i] + 0.02 * noise(rng);
    c.cost_weight = 1000 / p.step_length;
    for (double& m : c.lambda) m = noise(rng);
    cases.push_back(c);
  }
  return cases;
}

void ExpectHessianAgrees(const IntervalCase& c, const std::string& context, double step = 1e-5) {
  // Row by row against the row's largest entry (1e-8 of the largest overall as a floor). Measured:
  // at most 3e-5 on these cases, the differences' noise; asserted 2e-4.
  const Eigen::MatrixXd fd = DifferencedHessian(c, step);
  testing::ExpectRowsAgree(ExactHessian(c), fd, 2e-4, 1e-8 * fd.cwiseAbs().maxCoeff(), context);
}

TEST(IntervalHessianTest, FirstOrderSensitivitiesMatchTheStanceIntegration) {
  // Same quantities (T5, T6), written differently: agreement to the 1e-9 error control; with
  // and without a series tendon (k = 2, T13).
  for (const int m : {0, 2}) {
    for (const IntervalCase& c : GridCases(m, m == 2 ? 0.5 : 0.0)) {
      ih::State y;
      ih::Integrate(c.params, c.u0, y);
      stance::SensitivityState s{};
      for (int i = 0; i < 4; ++i) s[i] = c.u0[i];
      stance::IntegrateWithSensitivities(c.params, s);
      for (int i = 0; i < 5; ++i) EXPECT_NEAR(y[i], s[i], 1e-11);
      for (int j = 0; j < 7; ++j) {
        for (int i = 0; i < 4; ++i) EXPECT_NEAR(y[ih::FirstOrder(j) + i], s[5 + 4 * j + i], 1e-8);
        EXPECT_NEAR(y[ih::FirstOrder(j) + 4], s[5 + 4 * stance::kColumns + j], 1e-8);
      }
    }
  }
}

TEST(IntervalHessianTest, MatchesDifferencesOfExactGradientsOnTheEvenGrid) {
  const std::vector<IntervalCase> cases = GridCases(0);
  for (size_t k = 0; k < cases.size(); ++k)
    ExpectHessianAgrees(cases[k], "m = 0, interval " + std::to_string(k));
}

TEST(IntervalHessianTest, MatchesDifferencesOfExactGradientsOnTheEndRefinedGrid) {
  const std::vector<IntervalCase> cases = GridCases(2);
  for (size_t k = 0; k < cases.size(); ++k)
    ExpectHessianAgrees(cases[k], "m = 2, interval " + std::to_string(k));
}

TEST(IntervalHessianTest, MatchesDifferencesWhereTheLegSpeedCrossesZero) {
  // l' = e . v starts at -h l''/2, so that the power F l' crosses zero mid-interval, where the
  // smoothing's curvature s_pp = delta^2 / (2 r^3) peaks at 1 / (2 delta): the kink is ~c / (F l'')
  // = ~0.01 of the interval wide.
  IntervalCase c;
  c.params.h = 0.1;
  c.params.delta_per_h = 0.01;
  c.params.delta = c.params.delta_per_h * c.params.h;
  c.params.force_a = 1.6;
  c.params.force_b = 1.4;
  const double x = -0.2, y = 0.95, l = std::hypot(x, y);
  const double ex = x / l, ey = y / l;
  const double tangential = 0.6;  // speed across the leg
  const double leg_acceleration = c.params.force_a - ey + tangential * tangential / l;
  const double ldot = -0.5 * c.params.h * leg_acceleration;
  c.u0 = {x, y, ldot * ex - tangential * ey, ldot * ey + tangential * ex};
  c.cost_weight = 1000;
  c.lambda = {0.3, -0.7, 0.5, 0.2};
  // The power does change sign inside the interval (else this case tests nothing new).
  std::array<double, 4> u_end = c.u0;
  stance::IntegrateExact(c.params.force_a, c.params.force_b, c.params.h, c.params.gravity, u_end);
  const double ldot_end = (u_end[0] * u_end[2] + u_end[1] * u_end[3]) / std::hypot(u_end[0], u_end[1]);
  ASSERT_LT(ldot, 0);
  ASSERT_GT(ldot_end, 0);
  ExpectHessianAgrees(c, "l' crossing zero");
}

TEST(IntervalHessianTest, AdjointAgreesWithForwardSecondOrderSensitivities) {
  // Two exact methods (H2-H5 forward, H6 backward) on different steps: measured at most 8e-6 of a
  // row's largest entry, the 1e-5 guard on both second-order error controls; asserted 5e-5.
  for (const int m : {0, 2}) {
    const std::vector<IntervalCase> cases = GridCases(m);
    for (size_t k = 0; k < cases.size(); ++k) {
      const IntervalCase& c = cases[k];
      const Eigen::MatrixXd forward =
          ih::ForwardLagrangianHessian(c.params, c.u0, c.cost_weight, c.lambda.data());
      testing::ExpectRowsAgree(ExactHessian(c), forward, 5e-5, 1e-8 * forward.cwiseAbs().maxCoeff(),
                               "m = " + std::to_string(m) + ", interval " + std::to_string(k));
    }
  }
}

// A series tendon (T13): the power F (l' + (F_b - F_a)/(h k)) adds the force difference g as a
// direction of M and explicit F_a, F_b and h terms. Stiffnesses 2 (a soft tendon, where c_t is
// as large as l') and 16 (Srinivasan's), both grids. The step is 1e-6: at k = 2 the work's third
// derivative in the forces is large enough that 1e-5 leaves a truncation error of 3e-4 of a row
// (measured; 1e-6 agrees to 3e-6).
TEST(IntervalHessianTest, WithASeriesTendonMatchesDifferencesOfExactGradients) {
  for (const double k : {2.0, 16.0}) {
    for (const int m : {0, 2}) {
      const std::vector<IntervalCase> cases = GridCases(m, 1 / k);
      for (size_t i = 0; i < cases.size(); ++i)
        ExpectHessianAgrees(
            cases[i],
            "k = " + std::to_string(k) + ", m = " + std::to_string(m) + ", interval " + std::to_string(i),
            1e-6);
    }
  }
}

TEST(IntervalHessianTest, WithASeriesTendonAdjointAgreesWithForwardSecondOrderSensitivities) {
  for (const double k : {2.0, 16.0}) {
    const std::vector<IntervalCase> cases = GridCases(2, 1 / k);
    for (size_t i = 0; i < cases.size(); ++i) {
      const IntervalCase& c = cases[i];
      const Eigen::MatrixXd forward =
          ih::ForwardLagrangianHessian(c.params, c.u0, c.cost_weight, c.lambda.data());
      testing::ExpectRowsAgree(ExactHessian(c), forward, 5e-5, 1e-8 * forward.cwiseAbs().maxCoeff(),
                               "k = " + std::to_string(k) + ", interval " + std::to_string(i));
    }
  }
}

TEST(IntervalHessianTest, WithASeriesTendonTheWorkIsTheMuscles) {
  // The smoothed work of each interval against the exact muscle work of stance.cc's IntegrateExact
  // at a tiny smoothing (delta = 1e-9 h): the same integrand F (l' + c_t), to O(delta). And over
  // the grid the tendon changes the work's force gradients (else the terms above are idle).
  double moved = 0;
  for (const IntervalCase& rigid : GridCases(0)) {
    IntervalCase c = rigid;
    c.params.inverse_stiffness = 1 / 4.0;
    c.params.delta_per_h = 1e-9;
    c.params.delta = 1e-9 * c.params.h;
    stance::SensitivityState y{};
    for (int i = 0; i < 4; ++i) y[i] = c.u0[i];
    stance::IntegrateWithSensitivities(c.params, y);
    std::array<double, 4> u = c.u0;
    const stance::ExactWork exact =
        stance::IntegrateExact(c.params.force_a, c.params.force_b, c.params.h, c.params.gravity, u, 4.0);
    EXPECT_NEAR(y[4], exact.positive, 1e-9);
    const Eigen::VectorXd with_tendon = StanceGradient(c), without = StanceGradient(rigid);
    moved = std::max(moved, std::abs(with_tendon[5] - without[5]) / c.cost_weight);
  }
  EXPECT_GT(moved, 0.01);
}

}  // namespace
}  // namespace gaitopt
