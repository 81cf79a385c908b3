// The sparse multiple-shooting form's values and dense Jacobian from its triplets, for the
// derivative tests of tests/transcription/ (multiple_shooting_test, free_step_test).
#ifndef GAITOPT_TESTS_TRANSCRIPTION_SPARSE_VALUES_H_
#define GAITOPT_TESTS_TRANSCRIPTION_SPARSE_VALUES_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "tests/transcription/finite_differences.h"
#include "transcription/multiple_shooting.h"

namespace gaitopt::testing {

// (cost, constraints) at w.
inline Eigen::VectorXd SparseValues(MultipleShooting& t, const Eigen::VectorXd& w) {
  Eigen::VectorXd out(1 + t.num_constraints());
  out[0] = t.Cost(w);
  Eigen::VectorXd g(t.num_constraints());
  t.Constraints(w, g);
  out.tail(t.num_constraints()) = g;
  return out;
}

// The dense Jacobian of (cost, constraints) from the sparse triplets.
inline Eigen::MatrixXd SparseJacobian(MultipleShooting& t, const Eigen::VectorXd& w) {
  Eigen::MatrixXd j = Eigen::MatrixXd::Zero(1 + t.num_constraints(), t.num_variables());
  Eigen::VectorXd gradient(t.num_variables());
  t.CostGradient(w, gradient);
  j.row(0) = gradient.transpose();
  std::vector<double> values(t.jacobian_rows().size());
  t.JacobianValues(w, values.data());
  for (size_t e = 0; e < values.size(); ++e) j(1 + t.jacobian_rows()[e], t.jacobian_cols()[e]) += values[e];
  return j;
}

// The dense symmetric Hessian of sigma f + lambda^T g from its lower-triangle triplets.
inline Eigen::MatrixXd SparseHessian(MultipleShooting& t, const Eigen::VectorXd& w, double sigma,
                                     const Eigen::VectorXd& lambda) {
  std::vector<double> values(t.hessian_rows().size());
  t.HessianValues(w, sigma, lambda, values.data());
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(w.size(), w.size());
  for (size_t e = 0; e < values.size(); ++e) {
    const int r = t.hessian_rows()[e], c = t.hessian_cols()[e];
    EXPECT_GE(r, c) << "a Hessian entry above the diagonal";
    h(r, c) += values[e];
    if (r != c) h(c, r) += values[e];
  }
  return h;
}

// The sparse Hessian of sigma f + lambda^T g at w, multipliers uniform in [-1, 1] from a generator
// seeded `seed`, against central differences (steps `step` (1 + |w_j|)) of sigma grad f + J^T lambda
// assembled from the sparse Jacobian, symmetrised: row by row to `tolerance` of a row's largest
// entry (1e-8 of the largest overall as a floor), so that a wrong entry in a row of small second
// derivatives (the flight's, the leg lengths') is not hidden by the large ones of the stance.
inline void ExpectSparseHessianAgrees(MultipleShooting& t, const Eigen::VectorXd& w, double sigma,
                                      unsigned seed, double step, double tolerance,
                                      const std::string& context) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> unit(-1, 1);
  Eigen::VectorXd lambda(t.num_constraints());
  for (int i = 0; i < lambda.size(); ++i) lambda[i] = unit(rng);
  const auto lagrangian_gradient = [&](const Eigen::VectorXd& x) {
    const Eigen::MatrixXd j = SparseJacobian(t, x);
    return Eigen::VectorXd(sigma * j.row(0).transpose() +
                           j.bottomRows(t.num_constraints()).transpose() * lambda);
  };
  const Eigen::MatrixXd fd = CentralDifferences(
      lagrangian_gradient, w, [&w, step](Eigen::Index j) { return step * (1 + std::abs(w[j])); });
  const Eigen::MatrixXd h = SparseHessian(t, w, sigma, lambda);
  const Eigen::MatrixXd symmetric = 0.5 * (fd + fd.transpose());
  ExpectRowsAgree(h, symmetric, tolerance, 1e-8 * symmetric.cwiseAbs().maxCoeff(), context);
}

}  // namespace gaitopt::testing

#endif  // GAITOPT_TESTS_TRANSCRIPTION_SPARSE_VALUES_H_
