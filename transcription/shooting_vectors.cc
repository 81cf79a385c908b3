// The multiple-shooting vector and the paper's decision vector, each from the other
// (transcription/multiple_shooting.h): the knot states, and D with the free step.
#include <stdexcept>
#include <vector>

#include "model/trajectory.h"
#include "transcription/multiple_shooting.h"

namespace gaitopt {
namespace {

using S = ShootingLayout;
using P = DecisionLayout;

}  // namespace

Eigen::VectorXd ToMultipleShooting(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& z,
                                   const std::vector<MassState>& knot_states) {
  const int n = problem.intervals;
  if (z.size() != P::size(n)) throw std::invalid_argument("decision vector size does not match N");
  std::vector<MassState> states = knot_states;
  if (states.empty()) states = EvaluateGait(problem, z).knots;
  if (static_cast<int>(states.size()) != n + 1) throw std::invalid_argument("knot states do not match N + 1");
  Eigen::VectorXd w(S::size(n));
  for (int k = 0; k <= n; ++k) {
    w.segment<4>(S::state(k)) << states[k].x, states[k].y, states[k].xdot, states[k].ydot;
    w[S::force(k)] = z[P::kForce0 + k];
  }
  // u_0 is z's own initial state, whatever the knot states say.
  for (int i = 0; i < 4; ++i) w[S::state(0) + i] = z[S::paper_state(i)];
  w[S::stance_time(n)] = z[P::stance_time(n)];
  if (!problem.free_step) return w;
  Eigen::VectorXd with_step(S::size(n) + 1);
  with_step << w, problem.step_length;
  return with_step;
}

double StepLengthOf(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& w) {
  return problem.free_step ? w[S::step_length(problem.intervals)] : problem.step_length;
}

Eigen::VectorXd ToPaperDecision(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& w) {
  const int n = problem.intervals;
  if (w.size() != S::size(n) + (problem.free_step ? 1 : 0))
    throw std::invalid_argument("multiple-shooting vector size does not match N");
  Eigen::VectorXd z(P::size(n));
  for (int i = 0; i < 4; ++i) z[S::paper_state(i)] = w[S::state(0) + i];
  for (int k = 0; k <= n; ++k) z[P::kForce0 + k] = w[S::force(k)];
  z[P::stance_time(n)] = w[S::stance_time(n)];
  return z;
}

std::vector<MassState> KnotStates(const GaitProblem& problem, const Eigen::Ref<const Eigen::VectorXd>& w) {
  std::vector<MassState> states;
  for (int k = 0; k <= problem.intervals; ++k) {
    states.push_back({w[S::state(k)], w[S::state(k) + 1], w[S::state(k) + 2], w[S::state(k) + 3]});
  }
  return states;
}

}  // namespace gaitopt
