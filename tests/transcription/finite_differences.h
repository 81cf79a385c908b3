// Central differences and their comparison with exact derivatives: the one check every
// transcription's derivative tests share (tests/transcription/).
#ifndef GAITOPT_TESTS_TRANSCRIPTION_FINITE_DIFFERENCES_H_
#define GAITOPT_TESTS_TRANSCRIPTION_FINITE_DIFFERENCES_H_

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <algorithm>
#include <string>

namespace gaitopt::testing {

// The matrix of central differences (f(x + s_j e_j) - f(x - s_j e_j)) / (2 s_j), column j for
// variable j, of a vector function f; s_j = step(j).
template <typename Function, typename Step>
Eigen::MatrixXd CentralDifferences(const Function& f, const Eigen::VectorXd& x, const Step& step) {
  Eigen::MatrixXd out;
  for (Eigen::Index j = 0; j < x.size(); ++j) {
    const double s = step(j);
    Eigen::VectorXd plus = x, minus = x;
    plus[j] += s;
    minus[j] -= s;
    const Eigen::VectorXd column = (f(plus) - f(minus)) / (2 * s);
    if (j == 0) out.resize(column.size(), x.size());
    out.col(j) = column;
  }
  return out;
}

// Expects each row of `exact` to agree with the same row of `differences` to `tolerance` times
// that row's largest |entry| of `differences`, or times `floor` where that is larger (rows that
// are nearly zero).
inline void ExpectRowsAgree(const Eigen::MatrixXd& exact, const Eigen::MatrixXd& differences,
                            double tolerance, double floor, const std::string& context) {
  ASSERT_EQ(exact.rows(), differences.rows()) << context;
  ASSERT_EQ(exact.cols(), differences.cols()) << context;
  for (Eigen::Index i = 0; i < exact.rows(); ++i) {
    const double scale = std::max(floor, differences.row(i).cwiseAbs().maxCoeff());
    Eigen::Index column = 0;
    const double error = (exact.row(i) - differences.row(i)).cwiseAbs().maxCoeff(&column);
    EXPECT_LT(error, tolerance * scale)
        << "row " << i << " of " << exact.rows() << ", column " << column << ": " << context;
  }
}

}  // namespace gaitopt::testing

#endif  // GAITOPT_TESTS_TRANSCRIPTION_FINITE_DIFFERENCES_H_
