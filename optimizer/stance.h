// Private: integration of one stance grid interval, with and without forward sensitivities.
//
// On interval k the force is linear, F(sigma) = F_a (1 - sigma) + F_b sigma, in normalised time
// sigma = (tau - tau_k) / h in [0, 1], so every interval is integrated over the same [0, 1] and h
// enters as a parameter (docs/transcription.md, "Sensitivities").
#ifndef GAITOPT_OPTIMIZER_STANCE_H_
#define GAITOPT_OPTIMIZER_STANCE_H_

#include <array>
#include <vector>

namespace gaitopt::stance {

// Absolute and relative tolerance of the adaptive Dormand-Prince 5(4) stepper.
constexpr double kTolerance = 1e-12;

// Parameters of one interval: q = (F_a, F_b, h), and delta of the smoothed positive part.
struct IntervalParams {
  double force_a = 0;
  double force_b = 0;
  double h = 0;
  double delta = 0;        // smoothing width; delta = c h
  double delta_per_h = 0;  // c = d delta / d h
};

// State u = (x, y, xdot, ydot), smoothed work w, sensitivities S = du/d(u0, q) (4 x 7, column
// major) and s_w = dw/d(u0, q) (7). Columns: x0, y0, xdot0, ydot0, F_a, F_b, h.
constexpr int kColumns = 7;
constexpr int kSensitivityState = 5 + 4 * kColumns + kColumns;
using SensitivityState = std::array<double, kSensitivityState>;

// Integrates u, w and their sensitivities over one interval; `y` holds u on entry with w = 0,
// S = [I 0], s_w = 0 set by this function.
void IntegrateWithSensitivities(const IntervalParams& params, SensitivityState& y);

// The accepted steps of one adaptive integration of an interval, in normalised time (their sum is 1).
using StepSequence = std::vector<double>;

// As IntegrateWithSensitivities (the same steps, bit for bit), recording the accepted steps in
// `steps` (cleared first; it allocates only when it outgrows its capacity).
void AdaptWithSensitivities(const IntervalParams& params, SensitivityState& y, StepSequence& steps);

// Integrates with the fixed step sequence `steps` (a Dormand-Prince step each, no step-size
// control), so that u, w and S are smooth functions of (u0, q) for as long as the sequence is kept.
// Returns the largest embedded error estimate of the steps in units of the controller's tolerance
// (1: where the adaptive integration would have accepted the step with no margin).
double ReplayWithSensitivities(const IntervalParams& params, const StepSequence& steps, SensitivityState& y);

// Error estimate (in units of the tolerance) above which IntegrateSmooth gives up a step sequence
// and adapts a new one: 1, so that a replayed interval is as accurate as an adaptive one. With 10
// (the prototype's) the optimum's cost at (0.5, 0.5), N = 64, was 1.8e-10 (8e-9 relative) off the
// adaptive integration's at the same point, with 1 it is 1e-12, for as many IPOPT iterations
// (docs/transcription.md, "Sparse form (IPOPT)").
constexpr double kReplayErrorLimit = 1;

// One smooth map per interval (docs/transcription.md, "Sparse form (IPOPT)"): replays `steps` and
// adapts a new sequence only where it is empty or its error estimate exceeds kReplayErrorLimit.
// Returns true where it adapted.
bool IntegrateSmooth(const IntervalParams& params, SensitivityState& y, StepSequence& steps);

// Exact (unsmoothed) integration of one interval: u is advanced in place, and the leg work is
// split at every zero of the leg power F l' into its positive and negative parts.
struct ExactWork {
  double positive = 0;
  double negative = 0;
};
ExactWork IntegrateExact(double force_a, double force_b, double h, std::array<double, 4>& u);

}  // namespace gaitopt::stance

#endif  // GAITOPT_OPTIMIZER_STANCE_H_
