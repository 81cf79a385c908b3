// The sparse multiple-shooting transcription of the paper's discretised problem: the
// mass state at every knot is a variable, each grid interval is integrated from its own knot, and
// continuity ties the intervals together, so that the constraint Jacobian and the Hessian of the
// Lagrangian are block-banded. Same grid, forces, smoothing, bounds, flight and constraints as
// transcription/single_shooting.cc: at a common point the two give the same cost.
#ifndef GAITOPT_TRANSCRIPTION_MULTIPLE_SHOOTING_H_
#define GAITOPT_TRANSCRIPTION_MULTIPLE_SHOOTING_H_

#include <array>
#include <vector>

#include "model/problem.h"
#include "model/stance.h"
#include "transcription/sparse_nlp.h"

namespace gaitopt {

// z = (u_0, F_0, u_1, F_1, ..., u_N, F_N, tau_s) with u_k = (x, y, xdot, ydot) at knot k, and D
// after them with the free step.
struct ShootingLayout {
  static int state(int knot) { return 5 * knot; }
  static int force(int knot) { return 5 * knot + 4; }
  static int stance_time(int intervals) { return 5 * (intervals + 1); }
  static int size(int intervals) { return 5 * (intervals + 1) + 1; }
  static int step_length(int intervals) { return size(intervals); }  // with the free step
  // DecisionLayout's index of a knot state's component i = 0..3 (x, y, xdot, ydot).
  static int paper_state(int i) {
    constexpr int index[4] = {DecisionLayout::kX0, DecisionLayout::kY0, DecisionLayout::kXdot0,
                              DecisionLayout::kYdot0};
    return index[i];
  }
};

// Constraints, in this order: continuity Phi_k(u_k, F_k, F_k+1, h_k) - u_k+1 = 0 (4 N rows, k = 0..N-1),
// periodicity after the closed-form flight (eq. 2) x_f - x_0 - D, y_f - y_0, xdot_f - xdot_0,
// ydot_f - ydot_0 (4 rows), leg length L_k - 1 <= 0 at every knot (N + 1 rows), and with the free
// step the flight time's tau_s - D/V <= 0 (1 row).
// Cost: the smoothed positive work / D, the sum of the intervals' works (C_w with the work weights),
// plus C_swing(D) with the free step. One instance per thread.
class MultipleShooting : public SparseNlp {
 public:
  explicit MultipleShooting(const GaitProblem& problem);

  const GaitProblem& problem() const { return problem_; }
  // How many interval integrations adapted a new step sequence so far (the rest replayed theirs).
  long adaptations() const { return adaptations_; }
  int num_variables() const override { return ShootingLayout::size(problem_.intervals) + free_; }
  int num_constraints() const override { return 5 * problem_.intervals + 5 + free_; }
  void Bounds(Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper, Eigen::VectorXd& g_lower,
              Eigen::VectorXd& g_upper) const override;
  const std::vector<int>& jacobian_rows() const override { return jacobian_rows_; }
  const std::vector<int>& jacobian_cols() const override { return jacobian_cols_; }
  const std::vector<int>& hessian_rows() const override { return hessian_rows_; }
  const std::vector<int>& hessian_cols() const override { return hessian_cols_; }
  double Cost(const Eigen::Ref<const Eigen::VectorXd>& z) override;
  void CostGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                    Eigen::Ref<Eigen::VectorXd> gradient) override;
  void Constraints(const Eigen::Ref<const Eigen::VectorXd>& z, Eigen::Ref<Eigen::VectorXd> g) override;
  void JacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double* values) override;
  // Interval by interval: the exact Hessian of interval k's share of the Lagrangian over its 7
  // variables (u_k, F_k, F_k+1, tau_s) by second-order sensitivities (transcription/interval_hessian.h);
  // the flight's and the leg lengths' second derivatives in closed form.
  void HessianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double sigma,
                     const Eigen::Ref<const Eigen::VectorXd>& lambda, double* values) override;

 private:
  // Integrates every interval with sensitivities at z, unless z is the cached point: each replays
  // its kept step sequence (stance::IntegrateSmooth), so that the cost and the constraints are
  // smooth functions of z and not a new adaptive integration's at every point.
  void Update(const Eigen::Ref<const Eigen::VectorXd>& z);
  // The stance parameters of interval k at local variables q = (u_k, F_k, F_k+1, tau_s).
  stance::IntervalParams Params(int k, const double* q) const;
  // D: z's with the free step, else the problem's.
  double StepLength(const Eigen::Ref<const Eigen::VectorXd>& z) const {
    return free_ ? z[ShootingLayout::step_length(problem_.intervals)] : problem_.step_length;
  }
  // The work part of the cost, C_w (C at the paper's weights), without the swing cost.
  double WorkCost(const Eigen::Ref<const Eigen::VectorXd>& z);
  // With the free step: D's row of the Hessian (the cost's 1/D and C_swing, the flight's t_f).
  void StepHessian(const Eigen::Ref<const Eigen::VectorXd>& z, double sigma,
                   const Eigen::Ref<const Eigen::VectorXd>& lambda, double* values);
  // The constant sparsity patterns, once, in the constructor: the Jacobian's triplets, and the
  // Hessian's lower triangle with the entries' indices of each block.
  void BuildJacobianPattern();
  void BuildHessianPattern();

  GaitProblem problem_;
  int free_ = 0;                 // 1 with the free step: D is the last variable
  std::vector<double> weights_;  // h_k / tau_s
  std::vector<stance::SensitivityState> intervals_;
  std::vector<stance::StepSequence> steps_;  // each interval's kept step sequence
  long adaptations_ = 0;
  Eigen::VectorXd cached_z_;
  bool cached_ = false;
  std::vector<int> jacobian_rows_, jacobian_cols_, hessian_rows_, hessian_cols_;
  // Index into the Hessian triplets of each interval's lower-triangle entry (a >= b) of its 7 x 7
  // block, and of the flight and leg-length entries.
  std::vector<std::array<int, 49>> interval_entries_;
  std::vector<std::array<int, 3>> leg_entries_;  // (x x), (y x), (y y) of each knot
  int flight_xdot_entry_ = 0, flight_ydot_entry_ = 0, flight_tau_entry_ = 0;
  // With muscle-work weights, the cost's energy term: (xdot xdot), (ydot ydot) of knots 0 and N.
  std::array<int, 4> energy_entries_{};
  // With the free step, the entries (D, j) of D's row, j = 0..D, and the cost gradient's room.
  std::vector<int> step_entries_;
  Eigen::VectorXd gradient_;
};

// The paper's decision vector z (DecisionLayout) with the mass states at its N + 1 knots (empty:
// the single shot of z) as a multiple-shooting vector; with the free step, problem.step_length
// is appended as D.
Eigen::VectorXd ToMultipleShooting(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                                   const std::vector<MassState>& knot_states = {});
// The paper's decision vector of a multiple-shooting vector (u_0, the forces and tau_s).
Eigen::VectorXd ToPaperDecision(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& w);
// D of a multiple-shooting vector: its last entry with the free step, else the problem's.
double StepLengthOf(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& w);
// The knot states u_0..u_N of a multiple-shooting vector.
std::vector<MassState> KnotStates(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& w);

}  // namespace gaitopt

#endif  // GAITOPT_TRANSCRIPTION_MULTIPLE_SHOOTING_H_
