// The sparse multiple-shooting form's values and dense Jacobian from its triplets, for the
// derivative tests of tests/transcription/ (multiple_shooting_test, free_step_test).
#ifndef GAITOPT_TESTS_TRANSCRIPTION_SPARSE_VALUES_H_
#define GAITOPT_TESTS_TRANSCRIPTION_SPARSE_VALUES_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <vector>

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

}  // namespace gaitopt::testing

#endif  // GAITOPT_TESTS_TRANSCRIPTION_SPARSE_VALUES_H_
