// The interval's Hessian of the Lagrangian (docs/transcription.md, "Exact Hessian of the sparse
// form"): the ODE is Y' = g(Y, v, sigma) with g = h (f(u, F), s(p, c h)). LagrangianHessian runs the
// adjoint backward with the quadratures of (H6); ForwardLagrangianHessian, its check, integrates the
// second-order sensitivities forward, every derivative of g taken along the sensitivities' directions.
#include "transcription/interval_hessian.h"

#include <algorithm>
#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "model/dynamics.h"

namespace gaitopt::interval_hessian {
namespace {

namespace odeint = boost::numeric::odeint;

// As stance.cc: initial step in normalised time, adapted at once.
constexpr double kFirstStep = 0.05;
// Error control, forward and backward: Y as stance::kTolerance, the first-order sensitivities (and
// the adjoint) as stance.cc's 1e-9, the second-order ones (and the quadratures) at 1e-5, a guard
// that seldom binds: the steps of Y and S already resolve the smoothing's kink, and controlling the
// forward second order at 1e-7 nearly doubled the steps of IPOPT's iterates (15 against 8 per
// interval over cold solves at N = 8, 32, 128) for no change in its iterations.
constexpr double kFirstOrderTolerance = 1e-9;
constexpr double kSecondOrderTolerance = 1e-5;

// What every pair's right-hand side uses: h, c', the force, e, v, the smoothing's derivatives
// (H5) and the first variations along each column (H3).
struct Variations {
  double h, c, force, il, ex, ey, vx, vy, s_p, s_pp, s_pd, s_dd;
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
  const double d2p = v.force * d2ldot + v.dldot[a] * dforce_b + v.dldot[b] * dforce_a;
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

    // s(p, delta) of (T4) and its derivatives in p and delta (H5).
    const SmoothedPower smoothed = SmoothPositivePart(force * ldot, delta);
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

// Step-size control of both passes: the state and work (the first 5 components) at the stance
// integration's tolerance, then the first-order components, and from index `kSecondOrderStart` on
// the second-order ones (or quadratures) under their looser guard.
template <int kSecondOrderStart>
struct TieredErrorChecker {
  using value_type = double;
  using algebra_type = odeint::array_algebra;
  using operations_type = odeint::default_operations;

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

// The backward pass of LagrangianHessian: u, w and the u rows of S re-integrated from the
// forward pass's end, the adjoint mu_u of u (that of w is the constant cost weight) and the 28
// quadratures Q_ab' = S^_a^T M S^_b (H6).
constexpr int kBackwardQuadrature = 5 + 4 * kColumns + 4;
constexpr int kBackwardState = kBackwardQuadrature + kPairs;
using BackwardState = std::array<double, kBackwardState>;

// What every term of the backward pass uses at (u, sigma): h, c, the force and its derivative in
// each column, the leg's geometry, f, the smoothing's derivatives (H5), and
// E = (I - e e^T) / l, l'_r = (v - l' e) / l, l'_rr = -(l'_r e^T + e l'_r^T + l' E) / l.
struct BackwardPoint {
  double h, c, force, il, ldot;
  double e[2], v[2];
  std::array<double, 4> f;
  double s, s_p, s_d, s_pp, s_pd, s_dd;
  double E[2][2], ldot_r[2], ldot_rr[2][2];
  double dforce[kColumns];
};

BackwardPoint AtPoint(const stance::IntervalParams& p, const BackwardState& y, double sigma) {
  BackwardPoint pt;
  pt.h = p.h;
  pt.c = p.delta_per_h;
  const double delta = p.delta;
  const double x = y[0], yy = y[1], vx = y[2], vy = y[3];
  const double force = IntervalForce(p.force_a, p.force_b, sigma);
  const LegGeometry leg = Leg(x, yy, vx, vy);
  const double il = leg.inverse_length;
  const double e[2] = {leg.ex, leg.ey};
  const double v[2] = {vx, vy};
  const double ldot = leg.speed;
  pt.force = force;
  pt.il = il;
  pt.ldot = ldot;
  for (int i = 0; i < 2; ++i) {
    pt.e[i] = e[i];
    pt.v[i] = v[i];
  }
  pt.f = StanceRhs(leg, vx, vy, force, p.gravity.x, p.gravity.y);
  const double power = force * ldot;
  const SmoothedPower smoothed = SmoothPositivePart(power, delta);
  pt.s = smoothed.value;
  pt.s_p = smoothed.d_power;
  pt.s_d = smoothed.d_delta;
  pt.s_pp = smoothed.d_power_power;
  pt.s_pd = smoothed.d_power_delta;
  pt.s_dd = smoothed.d_delta_delta;
  for (int i = 0; i < 2; ++i) {
    pt.ldot_r[i] = (v[i] - ldot * e[i]) * il;
    for (int j = 0; j < 2; ++j) pt.E[i][j] = ((i == j ? 1.0 : 0.0) - e[i] * e[j]) * il;
  }
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j)
      pt.ldot_rr[i][j] = -(pt.ldot_r[i] * e[j] + e[i] * pt.ldot_r[j] + ldot * pt.E[i][j]) * il;
  }
  const double dforce[kColumns] = {0, 0, 0, 0, 1.0 - sigma, sigma, 0};
  for (int j = 0; j < kColumns; ++j) pt.dforce[j] = dforce[j];
  return pt;
}

// u and w re-integrated, and S' = h (A S + b dF) + f dh (T5), u rows only.
void StateAndSensitivityRhs(const BackwardPoint& pt, const BackwardState& y, BackwardState& dy) {
  const double h = pt.h, force = pt.force;
  const double* e = pt.e;
  const auto& E = pt.E;
  const std::array<double, 4>& f = pt.f;
  for (int i = 0; i < 4; ++i) dy[i] = h * f[i];
  dy[4] = h * pt.s;
  for (int j = 0; j < kColumns; ++j) {
    const double* col = &y[5 + 4 * j];
    double* dcol = &dy[5 + 4 * j];
    const double de0 = E[0][0] * col[0] + E[0][1] * col[1], de1 = E[1][0] * col[0] + E[1][1] * col[1];
    dcol[0] = h * col[2];
    dcol[1] = h * col[3];
    dcol[2] = h * (force * de0 + e[0] * pt.dforce[j]);
    dcol[3] = h * (force * de1 + e[1] * pt.dforce[j]);
    if (j == 6) {
      for (int i = 0; i < 4; ++i) dcol[i] += f[i];
    }
  }
}

// The adjoint mu_u = (mu_r, m) and what its equation and M share: q = E m and p_u = F (l'_r, e).
struct Adjoint {
  const double* mu;
  double m[2], q[2], p_u[4];
};

Adjoint AdjointAt(const BackwardPoint& pt, const BackwardState& y) {
  Adjoint a;
  const double force = pt.force;
  const auto& E = pt.E;
  a.mu = &y[5 + 4 * kColumns];
  a.m[0] = a.mu[2];
  a.m[1] = a.mu[3];
  a.q[0] = E[0][0] * a.m[0] + E[0][1] * a.m[1];
  a.q[1] = E[1][0] * a.m[0] + E[1][1] * a.m[1];
  a.p_u[0] = force * pt.ldot_r[0];
  a.p_u[1] = force * pt.ldot_r[1];
  a.p_u[2] = force * pt.e[0];
  a.p_u[3] = force * pt.e[1];
  return a;
}

// mu_u' = -(h A^T mu_u + mu_w h s_p p_u), A^T mu_u = (F E m, mu_r).
void AdjointRhs(const BackwardPoint& pt, const Adjoint& a, double mu_w, BackwardState& dy) {
  const double h = pt.h, force = pt.force, s_p = pt.s_p;
  const double* mu = a.mu;
  const double* q = a.q;
  const double* p_u = a.p_u;
  double* dmu = &dy[5 + 4 * kColumns];
  dmu[0] = -h * (force * q[0] + mu_w * s_p * p_u[0]);
  dmu[1] = -h * (force * q[1] + mu_w * s_p * p_u[1]);
  dmu[2] = -h * (mu[0] + mu_w * s_p * p_u[2]);
  dmu[3] = -h * (mu[1] + mu_w * s_p * p_u[3]);
}

// psi(u, F, delta) = mu_u^T f + mu_w s(p, delta) and its derivatives; M = the Hessian of
// h psi(u, F, c h) over (u, F, h) (H6).
void LagrangianCurvature(const BackwardPoint& pt, const Adjoint& a, double mu_w, double M[6][6]) {
  const double h = pt.h, c = pt.c, force = pt.force, il = pt.il, ldot = pt.ldot;
  const double s_p = pt.s_p, s_d = pt.s_d, s_pp = pt.s_pp, s_pd = pt.s_pd, s_dd = pt.s_dd;
  const double* e = pt.e;
  const auto& E = pt.E;
  const double* mu = a.mu;
  const double* m = a.m;
  const double* q = a.q;
  const double* p_u = a.p_u;
  const double me = m[0] * e[0] + m[1] * e[1];
  double K[2][2];  // m . e_rr = -(q e^T + e q^T + (m . e) E) / l
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) K[i][j] = -(q[i] * e[j] + e[i] * q[j] + me * E[i][j]) * il;
  }
  // uu: F K on rr, the work's s_pp p_u p_u^T + s_p p_uu with p_rr = F l'_rr, p_rv = F E, p_vv = 0.
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      double p_uu = 0, f_uu = 0;
      if (i < 2 && j < 2) {
        p_uu = force * pt.ldot_rr[i][j];
        f_uu = force * K[i][j];
      } else if (i < 2 && j >= 2) {
        p_uu = force * E[i][j - 2];
      } else if (i >= 2 && j < 2) {
        p_uu = force * E[j][i - 2];
      }
      M[i][j] = h * (f_uu + mu_w * (s_pp * p_u[i] * p_u[j] + s_p * p_uu));
    }
  }
  // uF: mu_u^T f_uF = (E m, 0); p_uF = l'_u = (l'_r, e); p_F = l'.
  const double ldot_u[4] = {pt.ldot_r[0], pt.ldot_r[1], e[0], e[1]};
  const double f_uF[4] = {q[0], q[1], 0, 0};
  const double psi_u[4] = {force * q[0] + mu_w * s_p * p_u[0], force * q[1] + mu_w * s_p * p_u[1],
                           mu[0] + mu_w * s_p * p_u[2], mu[1] + mu_w * s_p * p_u[3]};
  const double psi_f = me + mu_w * s_p * ldot;
  for (int i = 0; i < 4; ++i) {
    M[i][4] = M[4][i] = h * (f_uF[i] + mu_w * (s_pp * p_u[i] * ldot + s_p * ldot_u[i]));
    M[i][5] = M[5][i] = psi_u[i] + h * c * mu_w * s_pd * p_u[i];
  }
  M[4][4] = h * mu_w * s_pp * ldot * ldot;
  M[4][5] = M[5][4] = psi_f + h * c * mu_w * s_pd * ldot;
  M[5][5] = 2.0 * c * mu_w * s_d + h * c * c * mu_w * s_dd;
}

// Q_ab' = S^_a^T M S^_b, S^_a = (S_a, dF_a, dh_a).
void QuadratureRhs(const BackwardPoint& pt, const double M[6][6], const BackwardState& y, BackwardState& dy) {
  double hat[kColumns][6];
  for (int j = 0; j < kColumns; ++j) {
    for (int i = 0; i < 4; ++i) hat[j][i] = y[5 + 4 * j + i];
    hat[j][4] = pt.dforce[j];
    hat[j][5] = j == 6 ? 1.0 : 0.0;
  }
  double ms[kColumns][6];
  for (int j = 0; j < kColumns; ++j) {
    for (int i = 0; i < 6; ++i) {
      double sum = 0;
      for (int k = 0; k < 6; ++k) sum += M[i][k] * hat[j][k];
      ms[j][i] = sum;
    }
  }
  for (int b = 0; b < kColumns; ++b) {
    for (int a = 0; a <= b; ++a) {
      double sum = 0;
      for (int i = 0; i < 6; ++i) sum += hat[a][i] * ms[b][i];
      dy[kBackwardQuadrature + PairIndex(a, b)] = sum;
    }
  }
}

struct BackwardRhs {
  const stance::IntervalParams& p;
  double mu_w;

  void operator()(const BackwardState& y, BackwardState& dy, double sigma) const {
    const BackwardPoint pt = AtPoint(p, y, sigma);
    StateAndSensitivityRhs(pt, y, dy);
    const Adjoint adjoint = AdjointAt(pt, y);
    AdjointRhs(pt, adjoint, mu_w, dy);
    double M[6][6];
    LagrangianCurvature(pt, adjoint, mu_w, M);
    QuadratureRhs(pt, M, y, dy);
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

Eigen::Matrix<double, kColumns, kColumns> LagrangianHessian(const stance::IntervalParams& params,
                                                            const stance::SensitivityState& forward,
                                                            double cost_weight, const double* lambda) {
  BackwardState y{};
  for (int i = 0; i < 5 + 4 * kColumns; ++i) y[i] = forward[i];
  for (int i = 0; i < 4; ++i) y[5 + 4 * kColumns + i] = lambda[i];
  using Stepper = odeint::runge_kutta_dopri5<BackwardState>;
  using ErrorChecker = TieredErrorChecker<kBackwardQuadrature>;
  odeint::controlled_runge_kutta<Stepper, ErrorChecker> stepper{ErrorChecker()};
  odeint::integrate_adaptive(stepper, BackwardRhs{params, cost_weight}, y, 1.0, 0.0, -kFirstStep);
  Eigen::Matrix<double, kColumns, kColumns> hessian;
  for (int b = 0; b < kColumns; ++b) {
    for (int a = 0; a <= b; ++a) {
      // Q(1) = 0, so Q(0) = -(the integral over [0, 1]).
      hessian(a, b) = hessian(b, a) = -y[kBackwardQuadrature + PairIndex(a, b)];
    }
  }
  return hessian;
}

}  // namespace gaitopt::interval_hessian
