// The stall judge's Newton decrease against the exact decrease of quadratic programs.
#include "solvers/ipopt/newton_decrease.h"

#include <gtest/gtest.h>

#include <Eigen/LU>
#include <cmath>
#include <vector>

namespace gaitopt {
namespace {

// min f = sum_i a_i (x_i - c_i)^2 / 2 + b x_0 x_1 subject to x_0 + x_1 + x_2 = 1 (equality),
// x_0 - x_1 <= u (an inequality) and x_3 >= 0 (a bound).
class QuadraticProgram : public SparseNlp {
 public:
  std::vector<double> a = {2, 3, 1, 4}, c = {0.5, -1, 2, -1};
  double b = 0.5, u = 10;

  int num_variables() const override { return 4; }
  int num_constraints() const override { return 2; }
  void Bounds(Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper, Eigen::VectorXd& g_lower,
              Eigen::VectorXd& g_upper) const override {
    z_lower = Eigen::Vector4d(-1e19, -1e19, -1e19, 0);
    z_upper = Eigen::Vector4d::Constant(1e19);
    g_lower = Eigen::Vector2d(1, -1e19);
    g_upper = Eigen::Vector2d(1, u);
  }
  const std::vector<int>& jacobian_rows() const override { return jacobian_rows_; }
  const std::vector<int>& jacobian_cols() const override { return jacobian_cols_; }
  const std::vector<int>& hessian_rows() const override { return hessian_rows_; }
  const std::vector<int>& hessian_cols() const override { return hessian_cols_; }
  double Cost(const Eigen::Ref<const Eigen::VectorXd>& x) override {
    double f = b * x[0] * x[1];
    for (int i = 0; i < 4; ++i) f += 0.5 * a[i] * (x[i] - c[i]) * (x[i] - c[i]);
    return f;
  }
  void CostGradient(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) override {
    for (int i = 0; i < 4; ++i) g[i] = a[i] * (x[i] - c[i]);
    g[0] += b * x[1];
    g[1] += b * x[0];
  }
  void Constraints(const Eigen::Ref<const Eigen::VectorXd>& x, Eigen::Ref<Eigen::VectorXd> g) override {
    g[0] = x[0] + x[1] + x[2];
    g[1] = x[0] - x[1];
  }
  void JacobianValues(const Eigen::Ref<const Eigen::VectorXd>&, double* values) override {
    const double v[] = {1, 1, 1, 1, -1};
    std::copy(v, v + 5, values);
  }
  void HessianValues(const Eigen::Ref<const Eigen::VectorXd>&, double sigma,
                     const Eigen::Ref<const Eigen::VectorXd>&, double* values) override {
    const double v[] = {sigma * a[0], sigma * b, sigma * a[1], sigma * a[2], sigma * a[3]};
    std::copy(v, v + 5, values);
  }

 private:
  std::vector<int> jacobian_rows_ = {0, 0, 0, 1, 1}, jacobian_cols_ = {0, 1, 2, 0, 1};
  std::vector<int> hessian_rows_ = {0, 1, 1, 2, 3}, hessian_cols_ = {0, 0, 1, 2, 3};
};

// The stationarity residual at x with the multipliers given.
Eigen::VectorXd Residual(QuadraticProgram& qp, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                         const Eigen::VectorXd& z_lower) {
  Eigen::VectorXd r(4);
  qp.CostGradient(x, r);
  r[0] += lambda[0] + lambda[1];
  r[1] += lambda[0] - lambda[1];
  r[2] += lambda[0];
  return r - z_lower;
}

TEST(NewtonDecreaseTest, IsTheExactDecreaseOfAQuadraticProgramOnItsActiveSet) {
  // x_3's bound active (c_3 = -1 < 0: the optimum has x_3 = 0 with multiplier a_3 = 4), the
  // inequality inactive. Optimum of the equality part: minimise over x_0 + x_1 + x_2 = 1, by its
  // KKT system solved here independently of the function under test.
  QuadraticProgram qp;
  Eigen::Matrix4d k;
  k << qp.a[0], qp.b, 0, 1,  //
      qp.b, qp.a[1], 0, 1,   //
      0, 0, qp.a[2], 1,      //
      1, 1, 1, 0;
  const Eigen::Vector4d rhs(qp.a[0] * qp.c[0], qp.a[1] * qp.c[1], qp.a[2] * qp.c[2], 1);
  const Eigen::Vector4d solution = k.lu().solve(rhs);
  Eigen::VectorXd optimum(4);
  optimum << solution[0], solution[1], solution[2], 0;
  // A feasible point off the optimum, with arbitrary multipliers (the decrease does not depend on
  // them for linear constraints): x_3 on its bound, z_3 large against its zero slack.
  Eigen::VectorXd x(4);
  x << 0.3, 0.1, 0.6, 0;
  const Eigen::VectorXd lambda = Eigen::Vector2d(-0.7, 1e-14);
  const Eigen::VectorXd z_lower = Eigen::Vector4d(0, 0, 0, 4);
  const Eigen::VectorXd z_upper = Eigen::Vector4d::Zero();
  const double decrease = NewtonDecrease(qp, x, lambda, z_lower, z_upper, Residual(qp, x, lambda, z_lower));
  const double exact = qp.Cost(x) - qp.Cost(optimum);
  ASSERT_GT(exact, 0.1);
  EXPECT_NEAR(decrease, exact, 1e-12 * exact);
  // At the optimum itself it vanishes.
  const Eigen::VectorXd lambda_star = Eigen::Vector2d(-solution[3], 0);
  EXPECT_NEAR(
      NewtonDecrease(qp, optimum, lambda_star, z_lower, z_upper, Residual(qp, optimum, lambda_star, z_lower)),
      0.0, 1e-14);
}

TEST(NewtonDecreaseTest, AnActiveInequalityIsHeldAndAnActiveBoundIsNotMoved) {
  // With u = 0 and a multiplier on x_0 - x_1 <= 0 at x_0 = x_1, the step keeps x_0 = x_1: the
  // decrease is that of the problem with x_0 = x_1 (and x_3 = 0). Not holding it would let the
  // step reach the equality-only optimum, which has x_0 > x_1 and a larger decrease.
  QuadraticProgram qp;
  qp.u = 0;
  qp.c[0] = 2;  // pulls x_0 above x_1
  // The optimum with x_0 = x_1 = s, x_2 = 1 - 2 s: f(s) quadratic in s.
  const auto f = [&](double s) {
    Eigen::VectorXd x(4);
    x << s, s, 1 - 2 * s, 0;
    return qp.Cost(x);
  };
  // f(s) = A s^2 / 2 + B s + const; A and B from three values.
  const double f0 = f(0), f1 = f(1), fm = f(-1);
  const double curvature = f1 + fm - 2 * f0, slope = (f1 - fm) / 2;
  const double s_star = -slope / curvature;
  Eigen::VectorXd x(4);
  x << 0.2, 0.2, 0.6, 0;
  const Eigen::VectorXd lambda = Eigen::Vector2d(-0.5, 0.8);
  const Eigen::VectorXd z_lower = Eigen::Vector4d(0, 0, 0, 4);
  const double decrease =
      NewtonDecrease(qp, x, lambda, z_lower, Eigen::Vector4d::Zero(), Residual(qp, x, lambda, z_lower));
  EXPECT_NEAR(decrease, f(0.2) - f(s_star), 1e-12);
  // A bound whose multiplier is small against its slack is not active: x_3 = 1 may then move to
  // its unconstrained optimum c_3 = -1 too, which lowers f by a_3 (1 - c_3)^2 / 2 = 8 more.
  x[3] = 1;
  const Eigen::VectorXd z_small = Eigen::Vector4d(0, 0, 0, 1e-12);
  const double free_bound =
      NewtonDecrease(qp, x, lambda, z_small, Eigen::Vector4d::Zero(), Residual(qp, x, lambda, z_small));
  EXPECT_NEAR(free_bound - decrease, 8.0, 1e-9);
}

TEST(NewtonDecreaseTest, IsNotANumberWhereAHeldBoundWouldPullRatherThanPush) {
  // c_3 = 1: the optimum leaves the bound x_3 >= 0. Held there with a (wrongly) positive z_3, the
  // step's bound multiplier comes out negative, and the decrease on that active set is no bound
  // on the true one.
  QuadraticProgram qp;
  qp.c[3] = 1;
  Eigen::VectorXd x(4);
  x << 0.3, 0.1, 0.6, 0;
  const Eigen::VectorXd lambda = Eigen::Vector2d(-0.7, 0);
  const Eigen::VectorXd z_lower = Eigen::Vector4d(0, 0, 0, 4);
  EXPECT_TRUE(std::isnan(
      NewtonDecrease(qp, x, lambda, z_lower, Eigen::Vector4d::Zero(), Residual(qp, x, lambda, z_lower))));
}

TEST(NewtonDecreaseTest, IsNotANumberWhereTheModelHasNoMinimumAlongTheStep) {
  // Negative curvature in x_0, x_1 and x_2: the model is concave on x_0 + x_1 + x_2 = 1, and the
  // Newton step from any point that is not stationary goes uphill on it.
  QuadraticProgram qp;
  qp.a = {-1, -2, -1, 4};
  qp.b = 0;
  Eigen::VectorXd x(4);
  x << 0.3, 0.1, 0.6, 0;
  const Eigen::VectorXd lambda = Eigen::Vector2d(0, 0);
  const Eigen::VectorXd z_lower = Eigen::Vector4d(0, 0, 0, 4);
  EXPECT_TRUE(std::isnan(
      NewtonDecrease(qp, x, lambda, z_lower, Eigen::Vector4d::Zero(), Residual(qp, x, lambda, z_lower))));
}

}  // namespace
}  // namespace gaitopt
