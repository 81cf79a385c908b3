// Sparse multiple shooting: each interval is the optimizer's stance integration with
// forward sensitivities (model/stance.h), started from its own knot state.
#include "transcription/multiple_shooting.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <stdexcept>
#include <utility>

#include "model/cost.h"
#include "model/flight.h"
#include "transcription/interval_hessian.h"
#include "transcription/single_shooting.h"

namespace gaitopt {
namespace {

using S = ShootingLayout;
using P = DecisionLayout;

}  // namespace

MultipleShooting::MultipleShooting(const GaitProblem& problem)
    : problem_(problem), free_(problem.free_step ? 1 : 0) {
  ValidateProblem(problem);
  const int n = problem.intervals;
  for (int k = 0; k < n; ++k) weights_.push_back(problem.knot_fraction(k + 1) - problem.knot_fraction(k));
  intervals_.resize(n);
  // Room for the step sequences once, so that adapting one anew allocates nothing (tens of steps
  // are usual at the tolerance of 1e-12).
  steps_.resize(n);
  for (auto& steps : steps_) steps.reserve(256);
  cached_z_.resize(num_variables());
  gradient_.resize(num_variables());
  BuildJacobianPattern();
  BuildHessianPattern();
}

void MultipleShooting::BuildJacobianPattern() {
  const int n = problem_.intervals;
  const int it = S::stance_time(n);
  // Jacobian: continuity row 4k + i depends on u_k, F_k, F_k+1, tau_s and u_k+1 (i only).
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 4; ++i) {
      const int row = 4 * k + i;
      for (int j = 0; j < 4; ++j) {
        jacobian_rows_.push_back(row);
        jacobian_cols_.push_back(S::state(k) + j);
      }
      for (const int col : {S::force(k), S::force(k + 1), it, S::state(k + 1) + i}) {
        jacobian_rows_.push_back(row);
        jacobian_cols_.push_back(col);
      }
    }
  }
  // Periodicity row 4N + i: on u_N, tau_s and u_0 (all of them, some structurally zero).
  for (int i = 0; i < 4; ++i) {
    for (int j = 0; j < 4; ++j) {
      jacobian_rows_.push_back(4 * n + i);
      jacobian_cols_.push_back(S::state(n) + j);
    }
    jacobian_rows_.push_back(4 * n + i);
    jacobian_cols_.push_back(it);
    for (int j = 0; j < 4; ++j) {
      jacobian_rows_.push_back(4 * n + i);
      jacobian_cols_.push_back(S::state(0) + j);
    }
    if (free_) {
      jacobian_rows_.push_back(4 * n + i);
      jacobian_cols_.push_back(S::step_length(n));
    }
  }
  // Leg length row 4N + 4 + k: on x_k, y_k.
  for (int k = 0; k <= n; ++k) {
    for (int j = 0; j < 2; ++j) {
      jacobian_rows_.push_back(4 * n + 4 + k);
      jacobian_cols_.push_back(S::state(k) + j);
    }
  }
  // The flight time's row 5N + 5: on tau_s and D.
  if (free_) {
    for (const int col : {it, S::step_length(n)}) {
      jacobian_rows_.push_back(5 * n + 5);
      jacobian_cols_.push_back(col);
    }
  }
}

void MultipleShooting::BuildHessianPattern() {
  const int n = problem_.intervals;
  const int it = S::stance_time(n);
  // Hessian lower triangle: one 7 x 7 block per interval, overlapping its neighbours at F_k+1 and
  // tau_s; the flight couples xdot_N and ydot_N with tau_s; the leg lengths x_k, y_k.
  std::map<std::pair<int, int>, int> entries;
  const auto entry = [&](int row, int col) {
    const auto key = std::make_pair(std::max(row, col), std::min(row, col));
    const auto found = entries.find(key);
    if (found != entries.end()) return found->second;
    const int index = static_cast<int>(hessian_rows_.size());
    entries.emplace(key, index);
    hessian_rows_.push_back(key.first);
    hessian_cols_.push_back(key.second);
    return index;
  };
  for (int k = 0; k < n; ++k) {
    const int index[7] = {
        S::state(k), S::state(k) + 1, S::state(k) + 2, S::state(k) + 3, S::force(k), S::force(k + 1), it};
    std::array<int, 49> block{};
    for (int a = 0; a < 7; ++a) {
      for (int b = 0; b <= a; ++b) block[7 * a + b] = entry(index[a], index[b]);
    }
    interval_entries_.push_back(block);
  }
  flight_xdot_entry_ = entry(it, S::state(n) + 2);
  flight_ydot_entry_ = entry(it, S::state(n) + 3);
  flight_tau_entry_ = entry(it, it);
  for (int k = 0; k <= n; ++k) {
    leg_entries_.push_back({entry(S::state(k), S::state(k)), entry(S::state(k) + 1, S::state(k)),
                            entry(S::state(k) + 1, S::state(k) + 1)});
  }
  // Only where weighted, so that the paper's cost keeps its sparsity pattern (and MUMPS its ordering).
  if (!problem_.unweighted()) {
    for (int i = 0; i < 2; ++i) {
      energy_entries_[i] = entry(S::state(0) + 2 + i, S::state(0) + 2 + i);
      energy_entries_[2 + i] = entry(S::state(n) + 2 + i, S::state(n) + 2 + i);
    }
  }
  // D's row is dense: the cost's 1/D couples D with every variable the work depends on.
  if (free_) {
    for (int j = 0; j <= S::step_length(n); ++j) step_entries_.push_back(entry(S::step_length(n), j));
  }
}

void MultipleShooting::Bounds(Eigen::VectorXd& z_lower, Eigen::VectorXd& z_upper, Eigen::VectorXd& g_lower,
                              Eigen::VectorXd& g_upper) const {
  // The paper's bounds, its box on u_0 applied to every knot state (as to the segment starts of
  // transcription/single_shooting.cc's multiple shooting).
  const Transcription paper(problem_);
  const Eigen::VectorXd lower = paper.lower_bounds(), upper = paper.upper_bounds();
  const int n = problem_.intervals;
  z_lower.resize(num_variables());
  z_upper.resize(num_variables());
  for (int k = 0; k <= n; ++k) {
    for (int i = 0; i < 4; ++i) {
      z_lower[S::state(k) + i] = lower[S::paper_state(i)];
      z_upper[S::state(k) + i] = upper[S::paper_state(i)];
    }
    z_lower[S::force(k)] = lower[P::kForce0 + k];
    z_upper[S::force(k)] = upper[P::kForce0 + k];
  }
  z_lower[S::stance_time(n)] = lower[P::stance_time(n)];
  z_upper[S::stance_time(n)] = upper[P::stance_time(n)];
  if (free_) {
    z_lower[S::step_length(n)] = problem_.step_min;
    z_upper[S::step_length(n)] = problem_.step_max;
  }
  g_lower.setZero(num_constraints());
  g_upper.setZero(num_constraints());
  g_lower.tail(n + 1 + free_).setConstant(-std::numeric_limits<double>::infinity());
}

stance::IntervalParams MultipleShooting::Params(int k, const double* q) const {
  stance::IntervalParams params;
  params.delta_per_h = problem_.smoothing_per_h();
  params.gravity = {problem_.gravity_x(), problem_.gravity_y()};
  params.inverse_stiffness = problem_.tendon_compliance();
  params.h = weights_[k] * q[6];
  params.delta = params.delta_per_h * params.h;
  params.force_a = q[4];
  params.force_b = q[5];
  return params;
}

void MultipleShooting::Update(const Eigen::Ref<const Eigen::VectorXd>& z) {
  if (z.size() != num_variables()) {
    throw std::invalid_argument("multiple-shooting vector has " + std::to_string(z.size()) +
                                " entries, expected " + std::to_string(num_variables()));
  }
  if (cached_ && std::memcmp(z.data(), cached_z_.data(), sizeof(double) * z.size()) == 0) return;
  const int n = problem_.intervals;
  for (int k = 0; k < n; ++k) {
    const double q[7] = {z[S::state(k)], z[S::state(k) + 1], z[S::state(k) + 2],  z[S::state(k) + 3],
                         z[S::force(k)], z[S::force(k + 1)], z[S::stance_time(n)]};
    for (int i = 0; i < 4; ++i) intervals_[k][i] = q[i];
    if (stance::IntegrateSmooth(Params(k, q), intervals_[k], steps_[k])) ++adaptations_;
  }
  cached_z_ = z;
  cached_ = true;
}

double MultipleShooting::Cost(const Eigen::Ref<const Eigen::VectorXd>& z) {
  const double work_cost = WorkCost(z);
  if (!free_) return work_cost;
  return work_cost +
         SwingCostPerDistance(problem_.speed, StepLength(z), problem_.swing_cost, problem_.swing_exponent);
}

double MultipleShooting::WorkCost(const Eigen::Ref<const Eigen::VectorXd>& z) {
  Update(z);
  double work = 0;
  for (const auto& ode : intervals_) work += ode[4];
  // The muscle's loading of a series tendon at touchdown (T13), as in single_shooting.cc.
  if (!problem_.rigid_tendon()) work += TendonEnergy(z[S::force(0)], problem_.tendon_compliance());
  if (problem_.unweighted()) return work / StepLength(z);
  // C_w (S2c) as in transcription/single_shooting.cc, with the net work of the stance the energy change
  // between the knot states u_0 and u_N (equal to the integrated one where continuity holds).
  const int n = problem_.intervals;
  const double* u0 = z.data() + S::state(0);
  const double* un = z.data() + S::state(n);
  const double net =
      problem_.energy(un[0], un[1], un[2], un[3]) - problem_.energy(u0[0], u0[1], u0[2], u0[3]);
  const double b1 = problem_.positive_work_weight, b2 = problem_.negative_work_weight;
  return WeightedCostFromNetWork(b1, b2, work, net, StepLength(z));
}

void MultipleShooting::CostGradient(const Eigen::Ref<const Eigen::VectorXd>& z,
                                    Eigen::Ref<Eigen::VectorXd> gradient) {
  Update(z);
  const int n = problem_.intervals;
  gradient.setZero();
  const double b1 = problem_.positive_work_weight, b2 = problem_.negative_work_weight;
  const double d = StepLength(z);
  const double scale = (b1 + b2) / d;
  if (free_) {
    // The work part scales as 1/D: d/dD = -C_w/D; and the swing cost's slope.
    gradient[S::step_length(n)] =
        -WorkCost(z) / d + SwingCostSlope(problem_.speed, d, problem_.swing_cost, problem_.swing_exponent);
  }
  for (int k = 0; k < n; ++k) {
    const double* s_w = &intervals_[k][5 + 4 * stance::kColumns];
    for (int j = 0; j < 4; ++j) gradient[S::state(k) + j] += scale * s_w[j];
    gradient[S::force(k)] += scale * s_w[4];
    gradient[S::force(k + 1)] += scale * s_w[5];
    gradient[S::stance_time(n)] += scale * s_w[6] * weights_[k];
  }
  if (!problem_.rigid_tendon())
    gradient[S::force(0)] += scale * z[S::force(0)] * problem_.tendon_compliance();
  if (b2 == 0) return;
  // -B2/D dE(u_N) + B2/D dE(u_0), dE/du = (-g_x, -g_y, xdot, ydot).
  const double c = b2 / d;
  const double gx = problem_.gravity_x(), gy = problem_.gravity_y();
  for (const auto& [knot, sign] : {std::pair{n, -1.0}, std::pair{0, 1.0}}) {
    const int i = S::state(knot);
    gradient[i] += sign * c * -gx;
    gradient[i + 1] += sign * c * -gy;
    gradient[i + 2] += sign * c * z[i + 2];
    gradient[i + 3] += sign * c * z[i + 3];
  }
}

void MultipleShooting::Constraints(const Eigen::Ref<const Eigen::VectorXd>& z,
                                   Eigen::Ref<Eigen::VectorXd> g) {
  Update(z);
  const int n = problem_.intervals;
  for (int k = 0; k < n; ++k) {
    for (int i = 0; i < 4; ++i) g[4 * k + i] = intervals_[k][i] - z[S::state(k + 1) + i];
  }
  // Ballistic flight (eq. 2, gravity (g_x, g_y) = (-sin G, -cos G)) for t_f = D/V - tau_s, then
  // periodicity.
  const double* u = z.data() + S::state(n);
  const double d = StepLength(z);
  const double tf = d / problem_.speed - z[S::stance_time(n)];
  const double gx = problem_.gravity_x(), gy = problem_.gravity_y();
  const std::array<double, 4> landing = BallisticFlight(u, tf, gx, gy);
  g[4 * n + 0] = landing[0] - z[S::state(0)] - d;
  for (int i = 1; i < 4; ++i) g[4 * n + i] = landing[i] - z[S::state(0) + i];
  for (int k = 0; k <= n; ++k) g[4 * n + 4 + k] = std::hypot(z[S::state(k)], z[S::state(k) + 1]) - 1.0;
  if (free_) g[5 * n + 5] = -tf;  // the flight time's tau_s - D/V <= 0
}

void MultipleShooting::JacobianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double* values) {
  Update(z);
  const int n = problem_.intervals;
  int v = 0;
  for (int k = 0; k < n; ++k) {
    const Eigen::Map<const Eigen::Matrix<double, 4, stance::kColumns>> s(&intervals_[k][5]);
    for (int i = 0; i < 4; ++i) {
      for (int j = 0; j < 4; ++j) values[v++] = s(i, j);
      values[v++] = s(i, 4);
      values[v++] = s(i, 5);
      values[v++] = s(i, 6) * weights_[k];  // dh_k/dtau_s = w_k
      values[v++] = -1.0;
    }
  }
  // d(periodicity)/d(u_N, tau_s, u_0) with dt_f/dtau_s = -1, then, with the free step, d/dD with
  // dt_f/dD = 1/V (and the -D of x's row).
  const double* u = z.data() + S::state(n);
  const double per_v = 1 / problem_.speed;
  const double tf = StepLength(z) * per_v - z[S::stance_time(n)];
  const double gx = problem_.gravity_x(), gy = problem_.gravity_y();
  const double rows[4][9] = {{1, 0, tf, 0, -(u[2] + gx * tf), -1, 0, 0, 0},
                             {0, 1, 0, tf, -(u[3] + gy * tf), 0, -1, 0, 0},
                             {0, 0, 1, 0, -gx, 0, 0, -1, 0},
                             {0, 0, 0, 1, -gy, 0, 0, 0, -1}};
  const double by_step[4] = {(u[2] + gx * tf) * per_v - 1, (u[3] + gy * tf) * per_v, gx * per_v, gy * per_v};
  for (int i = 0; i < 4; ++i) {
    for (const double entry : rows[i]) values[v++] = entry;
    if (free_) values[v++] = by_step[i];
  }
  for (int k = 0; k <= n; ++k) {
    const double x = z[S::state(k)], y = z[S::state(k) + 1];
    const double leg = std::hypot(x, y);
    values[v++] = x / leg;
    values[v++] = y / leg;
  }
  if (free_) {
    values[v++] = 1;
    values[v++] = -per_v;
  }
}

void MultipleShooting::HessianValues(const Eigen::Ref<const Eigen::VectorXd>& z, double sigma,
                                     const Eigen::Ref<const Eigen::VectorXd>& lambda, double* values) {
  // The adjoint pass starts from each interval's first-order integration, which IPOPT has
  // evaluated at this z already (the Jacobian's).
  Update(z);
  const int n = problem_.intervals;
  const double tau_s = z[S::stance_time(n)];
  std::fill(values, values + hessian_rows_.size(), 0.0);
  const double b1 = problem_.positive_work_weight, b2 = problem_.negative_work_weight;
  const double d = StepLength(z);
  for (int k = 0; k < n; ++k) {
    const double q[7] = {z[S::state(k)],
                         z[S::state(k) + 1],
                         z[S::state(k) + 2],
                         z[S::state(k) + 3],
                         z[S::force(k)],
                         z[S::force(k + 1)],
                         tau_s};
    Eigen::Matrix<double, 7, 7> block = interval_hessian::LagrangianHessian(
        Params(k, q), intervals_[k], sigma * (b1 + b2) / d, lambda.data() + 4 * k);
    // The local variable is tau_s, not h_k = w_k tau_s (T11).
    block.row(6) *= weights_[k];
    block.col(6) *= weights_[k];
    const auto& entries = interval_entries_[k];
    for (int a = 0; a < 7; ++a) {
      for (int b = 0; b <= a; ++b) values[entries[7 * a + b]] += block(a, b);
    }
  }
  // The tendon's loading F_0^2/(2k) at touchdown: 1/k on (F_0, F_0), in the block of interval 0.
  if (!problem_.rigid_tendon())
    values[interval_entries_[0][7 * 4 + 4]] += sigma * (b1 + b2) / d * problem_.tendon_compliance();
  // The weighted cost's energy term: -B2/D E(u_N) + B2/D E(u_0), E's Hessian the unit matrix on the
  // velocities.
  if (!problem_.unweighted()) {
    const double c = sigma * b2 / d;
    values[energy_entries_[0]] += c;
    values[energy_entries_[1]] += c;
    values[energy_entries_[2]] -= c;
    values[energy_entries_[3]] -= c;
  }
  // Flight (eq. 2) with dt_f/dtau_s = -1: d2 x_f/dxdot_N dtau_s = -1, d2 y_f/dydot_N dtau_s = -1,
  // and from g t_f^2 / 2, d2 x_f/dtau_s^2 = g_x, d2 y_f/dtau_s^2 = g_y (-1 on level ground).
  const double* lambda_flight = lambda.data() + 4 * n;
  values[flight_xdot_entry_] -= lambda_flight[0];
  values[flight_ydot_entry_] -= lambda_flight[1];
  values[flight_tau_entry_] +=
      lambda_flight[0] * problem_.gravity_x() + lambda_flight[1] * problem_.gravity_y();
  // Leg length L = |(x, y)|: d2L = (I - e e^T) / L.
  for (int k = 0; k <= n; ++k) {
    const double mu = lambda[4 * n + 4 + k];
    const double x = z[S::state(k)], y = z[S::state(k) + 1];
    const double leg = std::hypot(x, y);
    const double ex = x / leg, ey = y / leg;
    values[leg_entries_[k][0]] += mu * (1 - ex * ex) / leg;
    values[leg_entries_[k][1]] += mu * (-ex * ey) / leg;
    values[leg_entries_[k][2]] += mu * (1 - ey * ey) / leg;
  }
  if (free_) StepHessian(z, sigma, lambda, values);
}

void MultipleShooting::StepHessian(const Eigen::Ref<const Eigen::VectorXd>& z, double sigma,
                                   const Eigen::Ref<const Eigen::VectorXd>& lambda, double* values) {
  const int n = problem_.intervals;
  const int step = S::step_length(n);
  const double d = StepLength(z), per_v = 1 / problem_.speed;
  // The cost C_w(z) + C_swing(D) with C_w = A(z)/D: d2/dD dz_j = -(dC_w/dz_j)/D, and
  // d2/dD2 = 2 C_w/D^2 + C_swing''.
  CostGradient(z, gradient_);
  const double work_cost = WorkCost(z);
  for (int j = 0; j < step; ++j) values[step_entries_[j]] += -sigma * gradient_[j] / d;
  values[step_entries_[step]] +=
      sigma * (2 * work_cost / (d * d) +
               SwingCostCurvature(problem_.speed, d, problem_.swing_cost, problem_.swing_exponent));
  // The flight's t_f = D/V - tau_s in x_f = x_N + xdot_N t_f + g_x t_f^2/2 (and y's): d2/dxdot_N dD
  // = 1/V, d2/dD2 = g_x/V^2, d2/dD dtau_s = -g_x/V.
  const double* lambda_flight = lambda.data() + 4 * n;
  const double pull = lambda_flight[0] * problem_.gravity_x() + lambda_flight[1] * problem_.gravity_y();
  values[step_entries_[S::state(n) + 2]] += lambda_flight[0] * per_v;
  values[step_entries_[S::state(n) + 3]] += lambda_flight[1] * per_v;
  values[step_entries_[S::stance_time(n)]] -= pull * per_v;
  values[step_entries_[step]] += pull * per_v * per_v;
}

}  // namespace gaitopt
