// The interval Hessian's independent check (docs/transcription.md, "Exact Hessian of the sparse
// form"): the second-order sensitivities of Y' = g(Y, v, sigma) integrated forward, every derivative
// of g taken along the sensitivities' directions (H2-H5), three times the adjoint's work.
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "model/dynamics.h"
#include "transcription/interval_hessian.h"
#include "transcription/interval_terms.h"

namespace gaitopt::interval_hessian {
namespace {

namespace odeint = boost::numeric::odeint;

// What every pair's right-hand side uses: h, c', the force, e, v, the smoothing's derivatives
// (H5) and the first variations along each column (H3).
struct Variations {
  double h, c, force, il, ex, ey, vx, vy, s_p, s_pp, s_pd, s_dd;
  TendonPower tendon;
  double dg[kColumns];  // the direction's change of F_b - F_a
  double dr[kColumns][2], dv[kColumns][2], de[kColumns][2], dl[kColumns];
  double dldot[kColumns], dp[kColumns], df[kColumns][4], ds[kColumns], dforce[kColumns];
};

// Right-hand side of pair (a, b)'s second-order sensitivities (H2, H4), t = Y_ab. kForce: the
// column is F_a or F_b (dF != 0); kStep: the column is h (dh = 1). The u0 columns have neither, and
// their vanishing explicit terms are compiled out.
template <bool kForceA, bool kStepA, bool kForceB, bool kStepB>
void PairRhs(const Variations& v, int a, int b, const double* t, double* dt) {
  const double dforce_a = kForceA ? v.dforce[a] : 0.0, dforce_b = kForceB ? v.dforce[b] : 0.0;
  const double dh_a = kStepA ? 1.0 : 0.0, dh_b = kStepB ? 1.0 : 0.0;
  // T_ab enters through E T_r and e . T_v only.
  const double dl_t = v.ex * t[0] + v.ey * t[1];
  const double cross = v.de[a][0] * v.dr[b][0] + v.de[a][1] * v.dr[b][1];  // dr_b^T E dr_a
  const double d2e[2] = {
      (t[0] - v.ex * dl_t - v.de[b][0] * v.dl[a] - v.de[a][0] * v.dl[b] - v.ex * cross) * v.il,
      (t[1] - v.ey * dl_t - v.de[b][1] * v.dl[a] - v.de[a][1] * v.dl[b] - v.ey * cross) * v.il};
  const double d2ldot = d2e[0] * v.vx + d2e[1] * v.vy + v.ex * t[2] + v.ey * t[3] + v.de[a][0] * v.dv[b][0] +
                        v.de[a][1] * v.dv[b][1] + v.de[b][0] * v.dv[a][0] + v.de[b][1] * v.dv[a][1];
  const double d2f[4] = {t[2], t[3], v.force * d2e[0] + dforce_a * v.de[b][0] + dforce_b * v.de[a][0],
                         v.force * d2e[1] + dforce_a * v.de[b][1] + dforce_b * v.de[a][1]};
  double d2p = v.force * d2ldot + v.dldot[a] * dforce_b + v.dldot[b] * dforce_a;
  if ((kForceA || kStepA || kForceB || kStepB) && v.tendon.on) {
    const TendonPower& t = v.tendon;
    const double dg_a = kForceA ? v.dg[a] : 0.0, dg_b = kForceB ? v.dg[b] : 0.0;
    d2p += t.p_fg * (dforce_a * dg_b + dforce_b * dg_a) + t.p_fh * (dforce_a * dh_b + dforce_b * dh_a) +
           t.p_gh * (dg_a * dh_b + dg_b * dh_a) + t.p_hh * dh_a * dh_b;
  }
  const double d2s = v.s_pp * v.dp[a] * v.dp[b] + v.s_pd * v.c * (v.dp[a] * dh_b + v.dp[b] * dh_a) +
                     v.s_dd * v.c * v.c * dh_a * dh_b + v.s_p * d2p;
  for (int i = 0; i < 4; ++i) dt[i] = v.h * d2f[i] + dh_a * v.df[b][i] + dh_b * v.df[a][i];
  dt[4] = v.h * d2s + dh_a * v.ds[b] + dh_b * v.ds[a];
}

// The right-hand side of Y, of its first-order sensitivities (T5, T6) and of its second-order
// ones (H2, H4), in normalised time. Columns 0-3 are u0, 4-5 the forces, 6 is h.
struct SecondOrderRhs {
  const stance::IntervalParams& p;

  void operator()(const State& y, State& dy, double sigma) const {
    Variations v;
    const double h = p.h, c = p.delta_per_h, delta = p.delta;
    const double x = y[0], yy = y[1], vx = y[2], vy = y[3];
    const double force = IntervalForce(p.force_a, p.force_b, sigma);
    const LegGeometry leg = Leg(x, yy, vx, vy);
    const double il = leg.inverse_length;
    const double ex = leg.ex, ey = leg.ey;  // e, the unit vector from foot to mass
    const double ldot = leg.speed;          // l' = e . v
    const std::array<double, 4> f = StanceRhs(leg, vx, vy, force, p.gravity.x, p.gravity.y);

    // s(p, delta) of (T4) and its derivatives in p and delta (H5); p with the tendon's share (T13).
    v.tendon = TendonAt(p, force);
    const SmoothedPower smoothed =
        SmoothPositivePart(v.tendon.on ? force * (ldot + v.tendon.c_t) : force * ldot, delta);
    const double s = smoothed.value, s_p = smoothed.d_power, s_d = smoothed.d_delta;
    v.h = h;
    v.c = c;
    v.force = force;
    v.il = il;
    v.ex = ex;
    v.ey = ey;
    v.vx = vx;
    v.vy = vy;
    v.s_p = s_p;
    v.s_pp = smoothed.d_power_power;
    v.s_pd = smoothed.d_power_delta;
    v.s_dd = smoothed.d_delta_delta;

    for (int i = 0; i < 4; ++i) dy[i] = h * f[i];
    dy[4] = h * s;

    // First variations along each column j (H3): dr, dv from S_j, the explicit dF_j, dh_j, and
    // from them de = (dr - e dl) / l, dl' = de . v + e . dv, dp = F dl' + l' dF, df, ds.
    const double dforce[kColumns] = {0, 0, 0, 0, 1.0 - sigma, sigma, 0};
    const double dh[kColumns] = {0, 0, 0, 0, 0, 0, 1};
    for (int j = 0; j < kColumns; ++j) {
      const double* col = &y[FirstOrder(j)];
      v.dforce[j] = dforce[j];
      v.dr[j][0] = col[0];
      v.dr[j][1] = col[1];
      v.dv[j][0] = col[2];
      v.dv[j][1] = col[3];
      v.dl[j] = ex * col[0] + ey * col[1];
      v.de[j][0] = (col[0] - ex * v.dl[j]) * il;
      v.de[j][1] = (col[1] - ey * v.dl[j]) * il;
      v.dldot[j] = v.de[j][0] * vx + v.de[j][1] * vy + ex * col[2] + ey * col[3];
      v.dp[j] = force * v.dldot[j] + ldot * dforce[j];
      v.dg[j] = kForceDifference[j];
      if (v.tendon.on) v.dp[j] += v.tendon.c_t * dforce[j] + v.tendon.p_g * v.dg[j] + v.tendon.p_h * dh[j];
      v.df[j][0] = col[2];
      v.df[j][1] = col[3];
      v.df[j][2] = force * v.de[j][0] + dforce[j] * ex;
      v.df[j][3] = force * v.de[j][1] + dforce[j] * ey;
      v.ds[j] = s_p * v.dp[j] + s_d * c * dh[j];
      // d(h f)/dv_j and d(h s)/dv_j.
      double* dcol = &dy[FirstOrder(j)];
      for (int i = 0; i < 4; ++i) dcol[i] = h * v.df[j][i] + dh[j] * f[i];
      dcol[4] = h * v.ds[j] + dh[j] * s;
    }

    const auto pair = [&](auto rhs, int a, int b) {
      rhs(v, a, b, &y[SecondOrder(a, b)], &dy[SecondOrder(a, b)]);
    };
    for (int b = 0; b < 4; ++b) {
      for (int a = 0; a <= b; ++a) pair(PairRhs<false, false, false, false>, a, b);
    }
    for (int b = 4; b < 6; ++b) {
      for (int a = 0; a < 4; ++a) pair(PairRhs<false, false, true, false>, a, b);
      for (int a = 4; a <= b; ++a) pair(PairRhs<true, false, true, false>, a, b);
    }
    for (int a = 0; a < 4; ++a) pair(PairRhs<false, false, false, true>, a, 6);
    for (int a = 4; a < 6; ++a) pair(PairRhs<true, false, false, true>, a, 6);
    pair(PairRhs<false, true, false, true>, 6, 6);
  }
};

}  // namespace

void Integrate(const stance::IntervalParams& params, const std::array<double, 4>& u0, State& y) {
  y.fill(0.0);
  for (int i = 0; i < 4; ++i) {
    y[i] = u0[i];
    y[FirstOrder(i) + i] = 1.0;  // S(0) = [I 0]; the second-order blocks start at 0
  }
  using Stepper = odeint::runge_kutta_dopri5<State>;
  using ErrorChecker = TieredErrorChecker<SecondOrder(0, 0)>;
  odeint::controlled_runge_kutta<Stepper, ErrorChecker> stepper{ErrorChecker()};
  odeint::integrate_adaptive(stepper, SecondOrderRhs{params}, y, 0.0, 1.0, kFirstStep);
}

Eigen::Matrix<double, kColumns, kColumns> ForwardLagrangianHessian(const stance::IntervalParams& params,
                                                                   const std::array<double, 4>& u0,
                                                                   double cost_weight, const double* lambda) {
  State y;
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
