// Private: how much a Newton step could still lower the cost at a stalled interior-point result
// (docs/transcription.md, "IPOPT's stalls at the noise floor").
#ifndef GAITOPT_SOLVERS_IPOPT_NEWTON_DECREASE_H_
#define GAITOPT_SOLVERS_IPOPT_NEWTON_DECREASE_H_

#include <Eigen/Core>

#include "transcription/sparse_nlp.h"

namespace gaitopt {

// The decrease of f that the Newton step of the equality-constrained quadratic model at x
// predicts: the constraints and bounds active at x (those whose multiplier is at least 1e3 times
// their slack) are held as equalities, the rest dropped, and
//   [H  A^T] [dx]     [r]
//   [A   0 ] [dm] = - [0],   decrease = -(r^T dx + dx^T H dx / 2) = -r^T dx / 2,
// with H the Hessian of the Lagrangian f + lambda^T g and r = grad f + J^T lambda - z_l + z_u the
// stationarity residual. In units of f. Since A dx = 0, the decrease is also dx^T H dx / 2, the
// model's curvature along the step: NaN where that is negative (the model has no minimum along the
// step), where a held inequality's or bound's multiplier changes sign in the step (the model's
// least lies off that constraint: the active set is wrong), or where the system is singular.
double NewtonDecrease(SparseNlp& nlp, const Eigen::VectorXd& x, const Eigen::VectorXd& lambda,
                      const Eigen::VectorXd& z_lower, const Eigen::VectorXd& z_upper,
                      const Eigen::VectorXd& residual);

}  // namespace gaitopt

#endif  // GAITOPT_SOLVERS_IPOPT_NEWTON_DECREASE_H_
