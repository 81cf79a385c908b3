#include "solvers/ipopt/newton_decrease.h"

#include <Eigen/SparseCore>
#include <Eigen/SparseLU>
#include <algorithm>
#include <cmath>
#include <limits>
#include <vector>

namespace gaitopt {
namespace {

// A bound or inequality whose multiplier is this many times its slack or more is active: at an
// interior-point result with complementarity ~1e-12 the active ones have slack ~1e-12 and
// multipliers of order 1, the others the reverse.
constexpr double kActiveRatio = 1e3;
// A held multiplier may cross zero by this much (relative to the largest held multiplier, or 1)
// in the step, as a degenerate one (zero at the optimum) does through rounding.
constexpr double kSignTolerance = 1e-6;

bool Active(double multiplier, double slack) {
  return multiplier > 0 && multiplier >= kActiveRatio * std::max(slack, 0.0);
}

}  // namespace

double NewtonDecrease(SparseNlp& nlp, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                      const Eigen::VectorXd& z_lower, const Eigen::VectorXd& z_upper,
                      const Eigen::VectorXd& residual) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const int n = nlp.num_variables(), m = nlp.num_constraints();
  Eigen::VectorXd x_lower, x_upper, g_lower, g_upper, g(m);
  nlp.Bounds(x_lower, x_upper, g_lower, g_upper);
  nlp.Constraints(x, g);

  // Rows of the active set below the n rows of H: each active constraint's Jacobian row, then a
  // unit row for each variable held at a bound. Each held inequality or bound keeps the multiplier
  // that must keep its sign after the step: `sign` times it is >= 0 (0: an equality, either sign).
  struct Held {
    int row;
    double multiplier;
    double sign;
  };
  std::vector<Held> held;
  std::vector<int> row_of_constraint(m, -1);
  int rows = n;
  for (int j = 0; j < m; ++j) {
    if (g_lower[j] == g_upper[j]) {
      row_of_constraint[j] = rows++;
    } else if (Active(lambda[j], g_upper[j] - g[j]) || Active(-lambda[j], g[j] - g_lower[j])) {
      held.push_back({rows, lambda[j], lambda[j] > 0 ? 1.0 : -1.0});
      row_of_constraint[j] = rows++;
    }
  }
  std::vector<Eigen::Triplet<double>> entries;
  for (int i = 0; i < n; ++i) {
    // The bound terms of the Lagrangian are -z_l (x - x_l) and +z_u (x - x_u): a unit row's
    // multiplier is -z_l or +z_u.
    if (Active(z_lower[i], x[i] - x_lower[i])) {
      held.push_back({rows, -z_lower[i], -1.0});
    } else if (Active(z_upper[i], x_upper[i] - x[i])) {
      held.push_back({rows, z_upper[i], 1.0});
    } else {
      continue;
    }
    entries.emplace_back(rows, i, 1.0);
    entries.emplace_back(i, rows, 1.0);
    ++rows;
  }
  std::vector<double> jacobian(nlp.jacobian_rows().size());
  nlp.JacobianValues(x, jacobian.data());
  for (size_t e = 0; e < jacobian.size(); ++e) {
    const int row = row_of_constraint[nlp.jacobian_rows()[e]];
    if (row < 0) continue;
    entries.emplace_back(row, nlp.jacobian_cols()[e], jacobian[e]);
    entries.emplace_back(nlp.jacobian_cols()[e], row, jacobian[e]);
  }
  std::vector<double> hessian(nlp.hessian_rows().size());
  nlp.HessianValues(x, 1.0, lambda, hessian.data());
  for (size_t e = 0; e < hessian.size(); ++e) {
    const int r = nlp.hessian_rows()[e], c = nlp.hessian_cols()[e];
    entries.emplace_back(r, c, hessian[e]);
    if (r != c) entries.emplace_back(c, r, hessian[e]);
  }
  Eigen::SparseMatrix<double> kkt(rows, rows);
  kkt.setFromTriplets(entries.begin(), entries.end());  // sums the duplicates
  Eigen::SparseLU<Eigen::SparseMatrix<double>> lu;
  lu.compute(kkt);
  if (lu.info() != Eigen::Success) return nan;
  Eigen::VectorXd rhs = Eigen::VectorXd::Zero(rows);
  rhs.head(n) = -residual;
  const Eigen::VectorXd step = lu.solve(rhs);
  if (lu.info() != Eigen::Success || !step.allFinite()) return nan;
  // A held inequality or bound whose multiplier changes sign in the step would be left at the
  // model's minimum: the active set is wrong, and the decrease not the model's least.
  double scale = 1;
  for (const Held& h : held) scale = std::max(scale, std::abs(h.multiplier));
  for (const Held& h : held) {
    if (h.sign * (h.multiplier + step[h.row]) < -kSignTolerance * scale) return nan;
  }
  const double decrease = -0.5 * residual.dot(step.head(n));
  return decrease >= 0 ? decrease : nan;
}

}  // namespace gaitopt
