// Private to transcription/ (used by the sparse form): the exact Hessian of one stance interval's share of
// the Lagrangian, by the adjoint of the interval's integration and second-order quadratures, and, as its
// check, by second-order forward sensitivities (docs/transcription.md, "Exact Hessian of the sparse form",
// eqs. H1-H6).
#ifndef GAITOPT_TRANSCRIPTION_INTERVAL_HESSIAN_H_
#define GAITOPT_TRANSCRIPTION_INTERVAL_HESSIAN_H_

#include <Eigen/Core>
#include <array>

#include "model/stance.h"

namespace gaitopt::interval_hessian {

// The interval's local variables v = (x0, y0, xdot0, ydot0, F_a, F_b, h), as stance::kColumns.
constexpr int kColumns = stance::kColumns;
// Symmetric pairs (a <= b) of them.
constexpr int kPairs = kColumns * (kColumns + 1) / 2;

// Y = (u, w) (5), its first-order sensitivities dY/dv_j (5 per column j) and its second-order
// ones d2Y/dv_a dv_b (5 per pair), in that order; u = (x, y, xdot, ydot), w the smoothed work.
constexpr int kState = 5 * (1 + kColumns + kPairs);
using State = std::array<double, kState>;

// Index of pair (a, b), a <= b < kColumns, in b (b + 1) / 2 + a order.
constexpr int PairIndex(int a, int b) {
  return a <= b ? b * (b + 1) / 2 + a : a * (a + 1) / 2 + b;
}
// Offsets into State of column j's first-order block and of pair (a, b)'s second-order block.
constexpr int FirstOrder(int j) {
  return 5 + 5 * j;
}
constexpr int SecondOrder(int a, int b) {
  return 5 * (1 + kColumns) + 5 * PairIndex(a, b);
}

// Integrates Y and its first- and second-order sensitivities over one interval (sigma from 0 to 1)
// from the mass state `u0`, by adaptive Dormand-Prince 5(4): Y at stance::kTolerance, the
// first-order sensitivities at 1e-9 (as stance::IntegrateWithSensitivities), the second-order ones
// at 1e-5.
void Integrate(const stance::IntervalParams& params, const std::array<double, 4>& u0, State& y);

// The 7 x 7 Hessian over v of cost_weight * w(1) + lambda^T u(1), lambda the 4 multipliers of the
// interval's continuity rows (H1), by a backward pass of the adjoint from `forward`, the end of the
// interval's first-order integration (stance::IntegrateWithSensitivities), with the quadratures of
// (H6); u, w and S are re-integrated backward alongside.
Eigen::Matrix<double, kColumns, kColumns> LagrangianHessian(const stance::IntervalParams& params,
                                                            const stance::SensitivityState& forward,
                                                            double cost_weight, const double* lambda);

// The same Hessian from the forward second-order sensitivities of Integrate: three times the work
// (docs/transcription.md), kept as the adjoint's independent check.
Eigen::Matrix<double, kColumns, kColumns> ForwardLagrangianHessian(const stance::IntervalParams& params,
                                                                   const std::array<double, 4>& u0,
                                                                   double cost_weight, const double* lambda);

}  // namespace gaitopt::interval_hessian

#endif  // GAITOPT_TRANSCRIPTION_INTERVAL_HESSIAN_H_
