// Private to sim/: one gait step in MuJoCo (stance with the knot forces, flight with F = 0), its
// RK4 sub-steps, and the step-to-step map built from it.
#ifndef GAITOPT_SIM_STEP_H_
#define GAITOPT_SIM_STEP_H_

#include <vector>

#include "sim/sim.h"
#include "sim/workspace.h"

namespace gaitopt::sim {

// Work from the start of a step to the zero of the power, on the cubic Hermite interpolant
// W(s) = dw (3s^2 - 2s^3) + m0 (s^3 - 2s^2 + s) + m1 (s^3 - s^2), s in [0, 1], with m = p dt at the
// ends (opposite signs). W'(s) = a s^2 + b s + m0 has exactly one zero in (0, 1).
double HermiteWorkToZero(double dw, double m0, double m1);

// The fewest whole steps of at most max_step that cover `duration`.
int StepsOfAtMost(double duration, double max_step);

// RK4 steps of each stance grid interval (docs/mujoco.md, "Sub-steps"): at most max_step long, and
// short enough that the Hermite split of the work at a zero of the power errs by at most
// split_tolerance * work_scale (0: no such bound).
std::vector<int> StanceSubSteps(const GaitProblem& p, const Eigen::Ref<const Eigen::VectorXd>& z,
                                double max_step, double work_scale, double split_tolerance);

struct StepOutcome {
  StepReport report;
  double end_x = 0;  // absolute x of the mass at the next touchdown
  int timesteps = 0;
  int warnings = 0;  // MuJoCo's warning counters, which mj_resetData clears
};

// Steps gait z of `p` in a workspace, each step on the grid's sub-steps of at most max_step. Holds
// references to its arguments; used on the workspace's thread.
class StepSimulator {
 public:
  StepSimulator(Workspace& w, const GaitProblem& p, const Eigen::Ref<const Eigen::VectorXd>& z,
                const std::vector<int>& sub_steps, double max_step)
      : w_(w), p_(p), z_(z), sub_steps_(sub_steps), max_step_(max_step) {}

  // One gait step from `touchdown` (relative to the foot at foot_x): stance with the knot forces
  // of z, then flight with F = 0. `knots`, if given, receives the state at every grid knot;
  // `samples`, if given, gets one sample per RK4 step with times from time_offset on.
  StepOutcome Step(const MassState& touchdown, double foot_x, std::vector<MassState>* knots,
                   std::vector<TrajectorySample>* samples = nullptr, double time_offset = 0) const;

  // The step-to-step map in absolute coordinates s = (x, y, xdot, ydot) at touchdown, the foot
  // placed at the nominal offset x - X0 (the paper's rule: the same position relative to the
  // body). Adds the step's MuJoCo warnings to *warnings.
  Eigen::Vector4d Map(const Eigen::Vector4d& s, int* warnings) const;

 private:
  Workspace& w_;
  const GaitProblem& p_;
  const Eigen::Ref<const Eigen::VectorXd> z_;  // a view of the caller's z
  const std::vector<int>& sub_steps_;
  double max_step_;
};

}  // namespace gaitopt::sim

#endif  // GAITOPT_SIM_STEP_H_
