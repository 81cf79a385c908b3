// The interval's Hessian of the Lagrangian (docs/transcription.md, "Exact Hessian of the sparse
// form"): the ODE is Y' = g(Y, v, sigma) with g = h (f(u, F), s(p, c h)). LagrangianHessian runs the
// adjoint backward with the quadratures of (H6); its check, ForwardLagrangianHessian, is in
// interval_hessian_forward.cc.
#include "transcription/interval_hessian.h"

#include <boost/numeric/odeint.hpp>
#include <cmath>

#include "model/dynamics.h"
#include "transcription/interval_terms.h"

namespace gaitopt::interval_hessian {
namespace {

namespace odeint = boost::numeric::odeint;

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
  TendonPower tendon;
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
  pt.tendon = TendonAt(p, force);
  const double power = pt.tendon.on ? force * (ldot + pt.tendon.c_t) : force * ldot;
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

// The local variables of M: u (4), F, h, and with a series tendon g = F_b - F_a.
constexpr int kLocal = 7;

// The tendon's terms of M: those of the rigid leg's M below, with the power's derivatives P_F =
// l' + c_t, P_h and P_g in place of l' and 0, less the rigid ones, and the pairs with g. P_t has no
// u dependence, so p_u, the adjoint and f's terms are the rigid leg's.
void TendonCurvature(const BackwardPoint& pt, const Adjoint& a, double mu_w, double M[kLocal][kLocal]) {
  const TendonPower& t = pt.tendon;
  const double c = pt.c, ldot = pt.ldot, s_p = pt.s_p, s_pp = pt.s_pp, s_pd = pt.s_pd;
  const double w = pt.h * mu_w;
  const double p_f = ldot + t.c_t, p_h = t.p_h, p_g = t.p_g;
  for (int i = 0; i < 4; ++i) {
    M[i][4] = M[4][i] = M[i][4] + w * s_pp * a.p_u[i] * t.c_t;
    M[i][5] = M[5][i] = M[i][5] + w * s_pp * a.p_u[i] * p_h;
    M[i][6] = M[6][i] = w * s_pp * a.p_u[i] * p_g;
  }
  M[4][4] += w * s_pp * t.c_t * (2 * ldot + t.c_t);
  M[4][5] = M[5][4] = M[4][5] + w * (s_pp * p_f * p_h + s_pd * c * t.c_t + s_p * t.p_fh) + mu_w * s_p * t.c_t;
  M[4][6] = M[6][4] = w * (s_pp * p_f * p_g + s_p * t.p_fg);
  M[5][5] += w * (s_pp * p_h * p_h + 2 * s_pd * c * p_h + s_p * t.p_hh) + 2 * mu_w * s_p * p_h;
  M[5][6] = M[6][5] = w * (s_pp * p_h * p_g + s_pd * c * p_g + s_p * t.p_gh) + mu_w * s_p * p_g;
  M[6][6] = w * s_pp * p_g * p_g;
}

// psi(u, F, delta) = mu_u^T f + mu_w s(p, delta) and its derivatives; M = the Hessian of
// h psi(u, F, c h) over (u, F, h) (H6), and over g with a series tendon (its terms below).
void LagrangianCurvature(const BackwardPoint& pt, const Adjoint& a, double mu_w, double M[kLocal][kLocal]) {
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
  for (int i = 0; i < kLocal; ++i) M[i][6] = M[6][i] = 0.0;
  if (pt.tendon.on) TendonCurvature(pt, a, mu_w, M);
}

// Q_ab' = S^_a^T M S^_b, S^_a = (S_a, dF_a, dh_a), and dg_a with a series tendon.
void QuadratureRhs(const BackwardPoint& pt, const double M[kLocal][kLocal], const BackwardState& y,
                   BackwardState& dy) {
  const int local = pt.tendon.on ? 7 : 6;
  double hat[kColumns][kLocal];
  for (int j = 0; j < kColumns; ++j) {
    for (int i = 0; i < 4; ++i) hat[j][i] = y[5 + 4 * j + i];
    hat[j][4] = pt.dforce[j];
    hat[j][5] = j == 6 ? 1.0 : 0.0;
    hat[j][6] = kForceDifference[j];
  }
  double ms[kColumns][kLocal];
  for (int j = 0; j < kColumns; ++j) {
    for (int i = 0; i < local; ++i) {
      double sum = 0;
      for (int k = 0; k < local; ++k) sum += M[i][k] * hat[j][k];
      ms[j][i] = sum;
    }
  }
  for (int b = 0; b < kColumns; ++b) {
    for (int a = 0; a <= b; ++a) {
      double sum = 0;
      for (int i = 0; i < local; ++i) sum += hat[a][i] * ms[b][i];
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
    double M[kLocal][kLocal];
    LagrangianCurvature(pt, adjoint, mu_w, M);
    QuadratureRhs(pt, M, y, dy);
  }
};

}  // namespace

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
