// Private to transcription/: what the interval Hessian's two passes share (interval_hessian.cc, the
// adjoint; interval_hessian_forward.cc, its forward check): their step-size control and the series
// tendon's share of the work's power.
#ifndef GAITOPT_TRANSCRIPTION_INTERVAL_TERMS_H_
#define GAITOPT_TRANSCRIPTION_INTERVAL_TERMS_H_

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "model/stance.h"
#include "transcription/interval_hessian.h"

namespace gaitopt::interval_hessian {

// As stance.cc: initial step in normalised time, adapted at once.
constexpr double kFirstStep = 0.05;
// Error control, forward and backward: Y as stance::kTolerance, the first-order sensitivities (and
// the adjoint) as stance.cc's 1e-9, the second-order ones (and the quadratures) at 1e-5, a guard
// that seldom binds: the steps of Y and S already resolve the smoothing's kink, and controlling the
// forward second order at 1e-7 nearly doubled the steps of IPOPT's iterates (15 against 8 per
// interval over cold solves at N = 8, 32, 128) for no change in its iterations.
constexpr double kFirstOrderTolerance = 1e-9;
constexpr double kSecondOrderTolerance = 1e-5;

// The series tendon's share of the muscle's power (T13), P_t = F g kappa / h with g = F_b - F_a and
// kappa = 1/k, and its derivatives in (F, g, h): the power is p = F l' + P_t, P_t = F c_t with the
// speed offset c_t = g kappa / h. All 0 for the rigid leg (kappa = 0), whose terms are skipped.
struct TendonPower {
  bool on = false;
  double c_t = 0, p_g = 0, p_h = 0, p_fg = 0, p_fh = 0, p_gh = 0, p_hh = 0;
};

inline TendonPower TendonAt(const stance::IntervalParams& p, double force) {
  TendonPower t;
  if (p.inverse_stiffness == 0) return t;
  const double kappa = p.inverse_stiffness, h = p.h;
  t.on = true;
  t.c_t = (p.force_b - p.force_a) * kappa / h;
  t.p_g = force * kappa / h;
  t.p_h = -force * t.c_t / h;
  t.p_fg = kappa / h;
  t.p_fh = -t.c_t / h;
  t.p_gh = -force * kappa / (h * h);
  t.p_hh = 2 * force * t.c_t / (h * h);
  return t;
}

// d(F_b - F_a) along each column: -1 for F_a, +1 for F_b.
constexpr double kForceDifference[kColumns] = {0, 0, 0, 0, -1, 1, 0};

// Step-size control of both passes: the state and work (the first 5 components) at the stance
// integration's tolerance, then the first-order components, and from index `kSecondOrderStart` on
// the second-order ones (or quadratures) under their looser guard.
template <int kSecondOrderStart>
struct TieredErrorChecker {
  using value_type = double;
  using algebra_type = boost::numeric::odeint::array_algebra;
  using operations_type = boost::numeric::odeint::default_operations;

  template <class St, class Deriv, class Err, class Time>
  double error(algebra_type&, const St& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    double worst = 0;
    for (size_t i = 0; i < x_old.size(); ++i) {
      const double tol = i < 5                                        ? stance::kTolerance
                         : i < static_cast<size_t>(kSecondOrderStart) ? kFirstOrderTolerance
                                                                      : kSecondOrderTolerance;
      const double scale = tol * (1.0 + std::abs(x_old[i]) + std::abs(dt) * std::abs(dxdt_old[i]));
      worst = std::max(worst, std::abs(x_err[i]) / scale);
    }
    return worst;
  }
};

}  // namespace gaitopt::interval_hessian

#endif  // GAITOPT_TRANSCRIPTION_INTERVAL_TERMS_H_
