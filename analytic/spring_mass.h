// The spring-mass gaits of a leg with a series tendon (docs/tendon.md, "Spring-mass gaits"): the
// muscle held at one length, so that the leg is a linear spring of stiffness k and rest length
// L0 <= 1, F = k (L0 - l), and the muscle does no work at all. The leg lands and lifts off unloaded
// at length L0, the stance is symmetric about the foot's vertical, and the flight is ballistic.
// Level ground; m = g = l_max = 1. Thread safety: pure functions.
#ifndef GAITOPT_ANALYTIC_SPRING_MASS_H_
#define GAITOPT_ANALYTIC_SPRING_MASS_H_

#include <optional>

#include "model/problem.h"

namespace gaitopt {

// One spring-mass gait of (V, D, k).
struct SpringMassGait {
  double rest_length = 1;    // L0, the leg's length at touchdown and liftoff
  MassState touchdown;       // relative to the foot; liftoff is its mirror image (-x, y, xdot, -ydot)
  double stance_time = 0;    // tau_s
  double flight_time = 0;    // D/V - tau_s = 2 ydot_liftoff (0: grounded running)
  double bottom_height = 0;  // y at mid-stance, over the foot: the leg at its shortest
  double bottom_speed = 0;   // xdot at mid-stance (ydot = 0 there)
  double peak_force = 0;     // k (L0 - bottom_height)
  // The leg's positive work per step, all of it the spring's: its energy at mid-stance, k (L0 - l)^2/2.
  double leg_positive_work = 0;
};

// The spring-mass running gait of (V, D) at stiffness k with a flight, at the longest rest length
// L0 <= 1 (of 0.01 steps down to 0.5) for which one exists; nullopt where none does. The stance
// from mid-stance (0, y_m) at speed (u, 0) is integrated to l = L0 (Dormand-Prince at 1e-12) and
// (y_m, u) solved by Newton's method for the period D/V = tau_s + t_f and the step
// D = 2 x_liftoff + xdot t_f, each to 1e-10.
// Searched for k <= kStiffest only: a stiffer spring's bounce lasts many of its periods
// 2 pi / sqrt(k), each of them resolved by the integrator, and tends to the rigid leg's elastic
// impulsive run.
constexpr double kStiffest = 1e4;
std::optional<SpringMassGait> SpringMassRunning(double speed, double step_length, double stiffness);

// The knot forces k (L0 - l(tau_i)) of `gait` on the grid of `problem` (the problem's N and end
// refinement): a decision vector z of the paper's layout, the mass at the gait's touchdown.
Eigen::VectorXd SpringMassDecision(const GaitProblem& problem, const SpringMassGait& gait);

}  // namespace gaitopt

#endif  // GAITOPT_ANALYTIC_SPRING_MASS_H_
