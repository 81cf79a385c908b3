// Private: integration of one stance grid interval, with and without forward sensitivities.
//
// On interval k the force is linear, F(sigma) = F_a (1 - sigma) + F_b sigma, in normalised time
// sigma = (tau - tau_k) / h in [0, 1], so every interval is integrated over the same [0, 1] and h
// enters as a parameter (docs/transcription.md, "Sensitivities").
#ifndef GAITOPT_MODEL_STANCE_H_
#define GAITOPT_MODEL_STANCE_H_

#include <array>
#include <limits>
#include <vector>

namespace gaitopt::stance {

// Absolute and relative tolerance of the adaptive Dormand-Prince 5(4) stepper.
constexpr double kTolerance = 1e-12;

// Gravity in the ground's frame (x along the ground in the direction of travel, y normal to it),
// in units of g: (-sin G, -cos G) on a slope of angle G, positive uphill; (0, -1) on level ground.
struct Gravity {
  double x = 0;
  double y = -1;
};

// Parameters of one interval: q = (F_a, F_b, h), and delta of the smoothed positive part.
struct IntervalParams {
  double force_a = 0;
  double force_b = 0;
  double h = 0;
  double delta = 0;        // smoothing width; delta = c h
  double delta_per_h = 0;  // c = d delta / d h
  Gravity gravity;         // constant: no column of the sensitivities
  // 1/k of a series tendon of stiffness k: the work is the muscle's, of power F (l' + F'/k) with
  // F' = (F_b - F_a)/h (docs/transcription.md, "The series tendon", T13); 0 is the paper's rigid leg.
  double inverse_stiffness = 0;
};

// State u = (x, y, xdot, ydot), smoothed work w (the muscle's with a series tendon), sensitivities S =
// du/d(u0, q) (4 x 7, column major) and s_w = dw/d(u0, q) (7). Columns: x0, y0, xdot0, ydot0, F_a, F_b, h.
constexpr int kColumns = 7;
constexpr int kSensitivityState = 5 + 4 * kColumns + kColumns;
using SensitivityState = std::array<double, kSensitivityState>;

// Integrates u, w and their sensitivities over one interval; `y` holds u on entry with w = 0,
// S = [I 0], s_w = 0 set by this function.
void IntegrateWithSensitivities(const IntervalParams& params, SensitivityState& y);

// The accepted steps of one adaptive integration of an interval, in normalised time (their sum is 1).
using StepSequence = std::vector<double>;

// A step sequence is adapted to half the tolerances (kAdaptFraction) and replayed for as long as
// every replayed step's embedded error estimate stays within the tolerances themselves
// (kReplayErrorLimit, in the tolerances' units). The factor 2 between the two is the hysteresis
// that keeps the sequence fixed near an optimum: with both at 1, every IPOPT iteration there
// re-adapted one or two intervals whose steps sat at the limit, the map jumped by ~1e-12, and the
// solve at (0.5, 0.5), m = 2, N = 256 stalled into a failed restoration. A replayed interval is as
// accurate as an adaptive one; with a limit of 10 (the prototype's) instead, the optimum's cost
// there was 1.8e-10 (8e-9 relative) off the adaptive integration's at the same point, at 1 it is
// <= 3e-12. The price: 2^(1/5) = 15 % more steps per adapted sequence.
constexpr double kAdaptFraction = 0.5;
constexpr double kReplayErrorLimit = 1;

// As IntegrateWithSensitivities, but to kAdaptFraction of its tolerances, recording the accepted
// steps in `steps` (cleared first; it allocates only when it outgrows its capacity).
void AdaptWithSensitivities(const IntervalParams& params, SensitivityState& y, StepSequence& steps);

// Integrates with the fixed step sequence `steps` (one Dormand-Prince step each, no step-size
// control), so that u, w and S are smooth functions of (u0, q) for as long as the sequence is kept,
// and S and s_w the exact derivatives of that map (the variational equations integrated by the
// same Runge-Kutta steps are the derivative of the steps). Returns the largest embedded error
// estimate of the steps in units of the tolerances (1: where the adaptive integration would just
// have accepted the step).
double ReplayWithSensitivities(const IntervalParams& params, const StepSequence& steps, SensitivityState& y);

// One smooth map per interval (docs/transcription.md, "Sparse form (IPOPT)"): replays `steps` and
// adapts a new sequence only where it is empty or a replayed step's error estimate exceeds
// kReplayErrorLimit. Returns true where it adapted.
bool IntegrateSmooth(const IntervalParams& params, SensitivityState& y, StepSequence& steps);

// Exact (unsmoothed) integration of one interval: u is advanced in place, and the leg work is
// split at every zero of the leg power F l' into its positive and negative parts. With a finite
// tendon stiffness k the work is the muscle's instead, of power F (l' + F'/k) (a muscle in series
// with a linear spring, F' = (F_b - F_a)/h; docs/transcription.md, "The series tendon"), split at
// its zeros; the motion is the same.
struct ExactWork {
  double positive = 0;
  double negative = 0;
};
ExactWork IntegrateExact(double force_a, double force_b, double h, Gravity gravity, std::array<double, 4>& u,
                         double tendon_stiffness = std::numeric_limits<double>::infinity());

}  // namespace gaitopt::stance

#endif  // GAITOPT_MODEL_STANCE_H_
