// Second-order forward sensitivities of the stance interval (docs/transcription.md, "Exact Hessian
// of the sparse form"): the ODE is Y' = g(Y, v, sigma) with g = h (f(u, F), s(p, c h)), and every
// derivative of g is taken along the directions of the sensitivities, so that no tensor is formed.
#include "ipopt/interval_hessian.h"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>

namespace gaitopt::interval_hessian {
namespace {

namespace odeint = boost::numeric::odeint;

// As stance.cc: initial step in normalised time, adapted at once.
constexpr double kFirstStep = 0.05;
// Error control: Y as stance::kTolerance, the first-order sensitivities as stance.cc's 1e-9, the
// second-order ones at 1e-5, a guard that seldom binds: the steps of Y and S already resolve the
// smoothing's kink, and controlling the second order at 1e-7 nearly doubled the steps of IPOPT's
// iterates (15 against 8 per interval at N = 32) for no change in its iterations (T16).
constexpr double kFirstOrderTolerance = 1e-9;
constexpr double kSecondOrderTolerance = 1e-5;

// The right-hand side of Y, of its first-order sensitivities (T5, T6) and of its second-order
// ones (T13, T14), in normalised time.
struct SecondOrderRhs {
  const stance::IntervalParams& p;

  void operator()(const State& y, State& dy, double sigma) const {
    const double h = p.h, c = p.delta_per_h, delta = p.delta;
    const double x = y[0], yy = y[1], vx = y[2], vy = y[3];
    const double force = p.force_a * (1.0 - sigma) + p.force_b * sigma;
    const double l = std::sqrt(x * x + yy * yy);
    const double il = 1.0 / l;
    const double ex = x * il, ey = yy * il;  // e, the unit vector from foot to mass
    const double ldot = ex * vx + ey * vy;   // l' = e . v
    const double f[4] = {vx, vy, force * ex, -1.0 + force * ey};

    // s(p, delta) of (T4) and its derivatives in p and delta (T15).
    const double power = force * ldot;
    const double r = std::sqrt(power * power + delta * delta);
    const double ir = r > 0 ? 1.0 / r : 0.0;
    const double ir3 = ir * ir * ir;
    const double s = 0.5 * (power + r - delta);
    const double s_p = 0.5 * (1.0 + power * ir);
    const double s_d = 0.5 * (r > 0 ? delta * ir - 1.0 : 0.0);
    const double s_pp = 0.5 * delta * delta * ir3;
    const double s_pd = -0.5 * power * delta * ir3;
    const double s_dd = 0.5 * power * power * ir3;

    for (int i = 0; i < 4; ++i) dy[i] = h * f[i];
    dy[4] = h * s;

    // First variations along each column j (T12): dr, dv from S_j, the explicit dF_j, dh_j, and
    // from them de = (dr - e dl) / l, dl' = de . v + e . dv, dp = F dl' + l' dF, df, ds.
    double dr[kColumns][2], dv[kColumns][2], de[kColumns][2], dl[kColumns];
    double dldot[kColumns], dp[kColumns], df[kColumns][4], ds[kColumns];
    const double dforce[kColumns] = {0, 0, 0, 0, 1.0 - sigma, sigma, 0};
    const double dh[kColumns] = {0, 0, 0, 0, 0, 0, 1};
    for (int j = 0; j < kColumns; ++j) {
      const double* col = &y[FirstOrder(j)];
      dr[j][0] = col[0];
      dr[j][1] = col[1];
      dv[j][0] = col[2];
      dv[j][1] = col[3];
      dl[j] = ex * dr[j][0] + ey * dr[j][1];
      de[j][0] = (dr[j][0] - ex * dl[j]) * il;
      de[j][1] = (dr[j][1] - ey * dl[j]) * il;
      dldot[j] = de[j][0] * vx + de[j][1] * vy + ex * dv[j][0] + ey * dv[j][1];
      dp[j] = force * dldot[j] + ldot * dforce[j];
      df[j][0] = dv[j][0];
      df[j][1] = dv[j][1];
      df[j][2] = force * de[j][0] + dforce[j] * ex;
      df[j][3] = force * de[j][1] + dforce[j] * ey;
      ds[j] = s_p * dp[j] + s_d * c * dh[j];
      // d(h f)/dv_j and d(h s)/dv_j.
      double* dcol = &dy[FirstOrder(j)];
      for (int i = 0; i < 4; ++i) dcol[i] = h * df[j][i] + dh[j] * f[i];
      dcol[4] = h * ds[j] + dh[j] * s;
    }

    // Second variations of each pair (T13, T14); T_ab enters only through E T_r and e . T_v.
    for (int b = 0; b < kColumns; ++b) {
      for (int a = 0; a <= b; ++a) {
        const double* t = &y[SecondOrder(a, b)];
        const double dl_t = ex * t[0] + ey * t[1];
        const double cross = de[a][0] * dr[b][0] + de[a][1] * dr[b][1];  // dr_b^T E dr_a
        double d2e[2];
        d2e[0] = (t[0] - ex * dl_t - de[b][0] * dl[a] - de[a][0] * dl[b] - ex * cross) * il;
        d2e[1] = (t[1] - ey * dl_t - de[b][1] * dl[a] - de[a][1] * dl[b] - ey * cross) * il;
        const double d2ldot = d2e[0] * vx + d2e[1] * vy + ex * t[2] + ey * t[3] + de[a][0] * dv[b][0] +
                              de[a][1] * dv[b][1] + de[b][0] * dv[a][0] + de[b][1] * dv[a][1];
        const double d2f[4] = {t[2], t[3], force * d2e[0] + dforce[a] * de[b][0] + dforce[b] * de[a][0],
                               force * d2e[1] + dforce[a] * de[b][1] + dforce[b] * de[a][1]};
        const double d2p = force * d2ldot + dldot[a] * dforce[b] + dldot[b] * dforce[a];
        const double d2s = s_pp * dp[a] * dp[b] + s_pd * c * (dp[a] * dh[b] + dp[b] * dh[a]) +
                           s_dd * c * c * dh[a] * dh[b] + s_p * d2p;
        double* dt = &dy[SecondOrder(a, b)];
        for (int i = 0; i < 4; ++i) dt[i] = h * d2f[i] + dh[a] * df[b][i] + dh[b] * df[a][i];
        dt[4] = h * d2s + dh[a] * ds[b] + dh[b] * ds[a];
      }
    }
  }
};

struct ErrorChecker {
  using value_type = double;
  using algebra_type = odeint::array_algebra;
  using operations_type = odeint::default_operations;

  template <class St, class Deriv, class Err, class Time>
  double error(algebra_type&, const St& x_old, const Deriv& dxdt_old, Err& x_err, Time dt) const {
    double worst = 0;
    for (size_t i = 0; i < x_old.size(); ++i) {
      const double tol = i < 5                                        ? stance::kTolerance
                         : i < static_cast<size_t>(SecondOrder(0, 0)) ? kFirstOrderTolerance
                                                                      : kSecondOrderTolerance;
      const double scale = tol * (1.0 + std::abs(x_old[i]) + std::abs(dt) * std::abs(dxdt_old[i]));
      worst = std::max(worst, std::abs(x_err[i]) / scale);
    }
    return worst;
  }
};

}  // namespace

int Integrate(const stance::IntervalParams& params, const std::array<double, 4>& u0, State& y) {
  y.fill(0.0);
  for (int i = 0; i < 4; ++i) {
    y[i] = u0[i];
    y[FirstOrder(i) + i] = 1.0;  // S(0) = [I 0]; the second-order blocks start at 0
  }
  using Stepper = odeint::runge_kutta_dopri5<State>;
  odeint::controlled_runge_kutta<Stepper, ErrorChecker> stepper{ErrorChecker()};
  return static_cast<int>(
      odeint::integrate_adaptive(stepper, SecondOrderRhs{params}, y, 0.0, 1.0, kFirstStep));
}

Eigen::Matrix<double, kColumns, kColumns> LagrangianHessian(const stance::IntervalParams& params,
                                                            const std::array<double, 4>& u0,
                                                            double cost_weight, const double* lambda,
                                                            State& y) {
  Integrate(params, u0, y);
  Eigen::Matrix<double, kColumns, kColumns> hessian;
  for (int b = 0; b < kColumns; ++b) {
    for (int a = 0; a <= b; ++a) {
      const double* t = &y[SecondOrder(a, b)];
      const double value =
          cost_weight * t[4] + lambda[0] * t[0] + lambda[1] * t[1] + lambda[2] * t[2] + lambda[3] * t[3];
      hessian(a, b) = value;
      hessian(b, a) = value;
    }
  }
  return hessian;
}

}  // namespace gaitopt::interval_hessian
