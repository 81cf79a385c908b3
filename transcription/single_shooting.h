// The paper's transcription (Methods): single shooting of the stance from the decision vector z,
// ballistic flight in closed form, and, with segments, a multiple-shooting variant for SLSQP.
// Thread safety: a Transcription owns its workspace; one instance per thread.
#ifndef GAITOPT_TRANSCRIPTION_SINGLE_SHOOTING_H_
#define GAITOPT_TRANSCRIPTION_SINGLE_SHOOTING_H_

#include <Eigen/Core>
#include <memory>

#include "model/problem.h"

namespace gaitopt {

// Smoothed cost, constraints and their exact gradients at one decision vector.
// Equalities (4 M): periodicity x_f - x_0 - D, y_f - y_0, xdot_f - xdot_0, ydot_f - ydot_0, then
// with M > 1 shooting segments the continuity u(tau_kj) - s_j of each segment start j = 1..M-1.
// Inequalities (N + 1): leg length L(tau_i) - 1 <= 0 at every knot; with the free step one more,
// the flight time's tau_s - D/V <= 0.
// With the free step (GaitProblem::free_step) D is z's last entry and the cost is the objective
// C_w + C_swing(D) (docs/swing-cost.md, "The free step").
struct TranscriptionValues {
  double cost = 0;                      // smoothed C
  Eigen::RowVectorXd cost_gradient;     // dC/dz
  Eigen::VectorXd equality;             // size 4
  Eigen::MatrixXd equality_jacobian;    // 4 x n
  Eigen::VectorXd inequality;           // size N + 1
  Eigen::MatrixXd inequality_jacobian;  // (N + 1) x n
};

// The paper's transcription: stance integrated knot to knot with forward sensitivities, ballistic
// flight in closed form. Owns its integration workspace; one instance per thread.
// With segments M > 1 (M divides N) it is a multiple-shooting variant, not the paper's: the states
// s_j = (x, y, xdot, ydot) at the knots j N/M, j = 1..M-1, are appended to z as decision variables
// and tied by continuity equalities; it conditions long unstable stances (docs/transcription.md).
class Transcription {
 public:
  explicit Transcription(const GaitProblem& problem, int segments = 1);
  ~Transcription();
  Transcription(const Transcription&) = delete;
  Transcription& operator=(const Transcription&) = delete;

  const GaitProblem& problem() const;
  int segments() const;
  int num_variables() const;
  // Index of D in z with the free step; -1 where D is fixed.
  int step_index() const;
  int num_inequalities() const;
  // Simple bounds on z: the paper's epsilon <= tau_s <= D/V and F_min <= F_i <= F_max, plus a box
  // on the initial state wide enough never to bind at an optimum (docs/transcription.md); with the
  // free step D_min <= D <= D_max and tau_s <= D_max/V.
  Eigen::VectorXd lower_bounds() const;
  Eigen::VectorXd upper_bounds() const;

  // Evaluates everything at z; a repeated call with the same z returns the cached values.
  const TranscriptionValues& Evaluate(const Eigen::Ref<const Eigen::VectorXd>& z);
  // Worst violation of constraints and bounds at z (equality |.|, inequality and bounds positive part).
  double MaxViolation(const Eigen::Ref<const Eigen::VectorXd>& z);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace gaitopt

#endif  // GAITOPT_TRANSCRIPTION_SINGLE_SHOOTING_H_
