// The transcription of the Methods: decision vector, bounds, smoothed cost, periodicity and
// leg-length constraints, with gradients chained interval by interval (docs/transcription.md).
#include "transcription/single_shooting.h"

#include <cmath>
#include <cstring>
#include <sstream>
#include <stdexcept>

#include "model/cost.h"
#include "model/flight.h"
#include "model/stance.h"

namespace gaitopt {
namespace {

using L = DecisionLayout;

// Box on the initial state. It only keeps SLSQP's line search away from absurd points: a periodic
// gait with L <= 1 has |X0| <= 1, 0 < Y0 <= 1, and velocities of order V + sqrt(D/V).
constexpr double kPositionBox = 1.0;
constexpr double kMaxStepTime = 1000.0;
double VelocityBox(const GaitProblem& p) {
  return 10.0 * (1.0 + p.speed + p.longest_step_time());
}

}  // namespace

struct Transcription::Impl {
  GaitProblem problem;
  int segments = 1;
  int n = 0;
  int step_index = -1;  // of D in z with the free step (the last entry), else -1
  Eigen::VectorXd cached_z;
  bool cached = false;
  TranscriptionValues values;
  // Workspace: sensitivity of the state at the current knot to z (rows x, y, xdot, ydot) and of
  // the smoothed work; allocated once.
  Eigen::Matrix<double, 4, Eigen::Dynamic> state_jacobian, next_jacobian;
  Eigen::RowVectorXd work_gradient;
  std::vector<double> knot_fractions;  // tau_k / tau_s
  stance::SensitivityState ode{};

  void Compute(const Eigen::Ref<const Eigen::VectorXd>& z);
  // The stance knot to knot from z, with the leg-length rows, the continuity rows of multiple
  // shooting, and the chain rule into state_jacobian and work_gradient; u ends at liftoff.
  // Returns the smoothed positive work.
  double IntegrateStance(const Eigen::Ref<const Eigen::VectorXd>& z, double u[4]);
  // C_w (S2c) and its gradient from the smoothed work, replacing C's.
  void WeightCost(const Eigen::Ref<const Eigen::VectorXd>& z, const double u[4], double work);
  // The ballistic flight from liftoff u, then the periodicity rows.
  void Periodicity(const Eigen::Ref<const Eigen::VectorXd>& z, const double u[4]);
  // With the free step: the swing cost and D's column of the cost, and the flight-time row.
  void FreeStep(const Eigen::Ref<const Eigen::VectorXd>& z);
  // D: the decision variable with the free step, else the problem's.
  double StepLength(const Eigen::Ref<const Eigen::VectorXd>& z) const {
    return step_index >= 0 ? z[step_index] : problem.step_length;
  }
};

void Transcription::Impl::Compute(const Eigen::Ref<const Eigen::VectorXd>& z) {
  double u[4] = {z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]};
  const double work = IntegrateStance(z, u);
  const double d = StepLength(z);
  values.cost = work / d;
  values.cost_gradient = work_gradient / d;
  if (!problem.unweighted()) WeightCost(z, u, work);
  Periodicity(z, u);
  if (step_index >= 0) FreeStep(z);
}

void Transcription::Impl::FreeStep(const Eigen::Ref<const Eigen::VectorXd>& z) {
  // The objective C_w + C_swing(D): the work part scales as 1/D, so its D derivative is -C_w/D.
  const double d = z[step_index], v = problem.speed;
  const double c = problem.swing_cost, k = problem.swing_exponent;
  values.cost_gradient[step_index] = -values.cost / d + SwingCostSlope(v, d, c, k);
  values.cost += SwingCostPerDistance(v, d, c, k);
  // The flight lasts t_f = D/V - tau_s >= 0: tau_s - D/V <= 0 (the fixed step's bound on tau_s).
  const int row = problem.intervals + 1;
  values.inequality[row] = z[L::stance_time(problem.intervals)] - d / v;
  values.inequality_jacobian.row(row).setZero();
  values.inequality_jacobian(row, L::stance_time(problem.intervals)) = 1;
  values.inequality_jacobian(row, step_index) = -1 / v;
}

double Transcription::Impl::IntegrateStance(const Eigen::Ref<const Eigen::VectorXd>& z, double u[4]) {
  const int intervals = problem.intervals;
  const int it = L::stance_time(intervals);
  const double stance_time = z[it];

  state_jacobian.setZero();
  state_jacobian(0, L::kX0) = 1;
  state_jacobian(1, L::kY0) = 1;
  state_jacobian(2, L::kXdot0) = 1;
  state_jacobian(3, L::kYdot0) = 1;
  work_gradient.setZero();
  double work = 0;

  const auto leg_length_row = [&](int knot) {
    const double leg = std::hypot(u[0], u[1]);
    values.inequality[knot] = leg - 1.0;
    values.inequality_jacobian.row(knot) =
        (u[0] / leg) * state_jacobian.row(0) + (u[1] / leg) * state_jacobian.row(1);
  };
  leg_length_row(0);

  stance::IntervalParams params;
  params.delta_per_h = problem.smoothing_per_h();
  params.gravity = {problem.gravity_x(), problem.gravity_y()};
  params.inverse_stiffness = problem.tendon_compliance();
  const int per_segment = intervals / segments;
  for (int k = 0; k < intervals; ++k) {
    if (k > 0 && k % per_segment == 0) {
      // Multiple shooting: the state arriving at the segment start must equal the segment's own
      // initial state s_j (a decision variable), and the next segment starts from s_j.
      const int j = k / per_segment;
      const int offset = L::size(intervals) + 4 * (j - 1);
      for (int i = 0; i < 4; ++i) {
        values.equality[4 * j + i] = u[i] - z[offset + i];
        values.equality_jacobian.row(4 * j + i) = state_jacobian.row(i);
        values.equality_jacobian(4 * j + i, offset + i) -= 1;
        u[i] = z[offset + i];
      }
      state_jacobian.setZero();
      for (int i = 0; i < 4; ++i) state_jacobian(i, offset + i) = 1;
    }
    // Interval k is h_k = w_k tau_s long, w_k = 1/N on the even grid.
    const double w = knot_fractions[k + 1] - knot_fractions[k];
    params.h = w * stance_time;
    params.delta = params.delta_per_h * params.h;
    params.force_a = z[L::kForce0 + k];
    params.force_b = z[L::kForce0 + k + 1];
    for (int i = 0; i < 4; ++i) ode[i] = u[i];
    stance::IntegrateWithSensitivities(params, ode);

    // Chain rule: d(u_{k+1})/dz = S_u du_k/dz + S_Fa e_{F_k} + S_Fb e_{F_k+1} + S_h w_k e_{tau_s}.
    const Eigen::Map<const Eigen::Matrix<double, 4, stance::kColumns>> s(&ode[5]);
    const Eigen::Map<const Eigen::Matrix<double, 1, stance::kColumns>> s_w(&ode[5 + 4 * stance::kColumns]);
    next_jacobian.noalias() = s.leftCols<4>() * state_jacobian;
    next_jacobian.col(L::kForce0 + k) += s.col(4);
    next_jacobian.col(L::kForce0 + k + 1) += s.col(5);
    next_jacobian.col(it) += s.col(6) * w;
    work_gradient.noalias() += s_w.leftCols<4>() * state_jacobian;
    work_gradient[L::kForce0 + k] += s_w[4];
    work_gradient[L::kForce0 + k + 1] += s_w[5];
    work_gradient[it] += s_w[6] * w;
    state_jacobian.swap(next_jacobian);
    work += ode[4];
    for (int i = 0; i < 4; ++i) u[i] = ode[i];
    leg_length_row(k + 1);
  }
  if (!problem.rigid_tendon()) {
    // The muscle loads the tendon to F_0 at touchdown: positive work F_0^2/(2k) (T13). Its unloading
    // at liftoff is negative work, in the net work E(u_N) - E(u_0) of C_w.
    const double f0 = z[L::kForce0];
    work += TendonEnergy(f0, problem.tendon_compliance());
    work_gradient[L::kForce0] += f0 * problem.tendon_compliance();
  }
  return work;
}

void Transcription::Impl::WeightCost(const Eigen::Ref<const Eigen::VectorXd>& z, const double u[4],
                                     double work) {
  // C_w (S2c) with the smoothed parts: s(p) - s(-p) = p, so B1 W+_s + B2 W-_s is
  // (B1 + B2) W+_s - B2 W_net, and the net work of the integrated stance is its energy change
  // E(u_N) - E(u_0) (to the integration's tolerance).
  const double b1 = problem.positive_work_weight, b2 = problem.negative_work_weight;
  const double gx = problem.gravity_x(), gy = problem.gravity_y();
  const double net = problem.energy(u[0], u[1], u[2], u[3]) -
                     problem.energy(z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]);
  const double d = StepLength(z);
  values.cost = WeightedCostFromNetWork(b1, b2, work, net, d);
  // dE/du = (-g_x, -g_y, xdot, ydot), at u_N through its sensitivities, at u_0 directly.
  const Eigen::RowVector4d energy_gradient(-gx, -gy, u[2], u[3]);
  values.cost_gradient.noalias() =
      ((b1 + b2) / d) * work_gradient - (b2 / d) * (energy_gradient * state_jacobian);
  values.cost_gradient[L::kX0] -= b2 / d * gx;
  values.cost_gradient[L::kY0] -= b2 / d * gy;
  values.cost_gradient[L::kXdot0] += b2 / d * z[L::kXdot0];
  values.cost_gradient[L::kYdot0] += b2 / d * z[L::kYdot0];
}

void Transcription::Impl::Periodicity(const Eigen::Ref<const Eigen::VectorXd>& z, const double u[4]) {
  const int it = L::stance_time(problem.intervals);
  const double stance_time = z[it];
  // Ballistic flight (eq. 2, gravity (g_x, g_y) = (-sin G, -cos G)) for t_f = D/V - tau_s, then
  // periodicity; dt_f/dtau_s = -1 (and dt_f/dD = 1/V with the free step).
  const double d = StepLength(z);
  const double tf = d / problem.speed - stance_time;
  const double gx = problem.gravity_x(), gy = problem.gravity_y();
  const auto [x_f, y_f, xdot_f, ydot_f] = BallisticFlight(u, tf, gx, gy);
  values.equality.head<4>() << x_f - z[L::kX0] - d, y_f - z[L::kY0], xdot_f - z[L::kXdot0],
      ydot_f - z[L::kYdot0];
  auto& jac = values.equality_jacobian;
  jac.row(0) = state_jacobian.row(0) + tf * state_jacobian.row(2);
  jac(0, it) -= xdot_f;
  jac(0, L::kX0) -= 1;
  jac.row(1) = state_jacobian.row(1) + tf * state_jacobian.row(3);
  jac(1, it) -= ydot_f;
  jac(1, L::kY0) -= 1;
  jac.row(2) = state_jacobian.row(2);
  jac(2, it) -= gx;
  jac(2, L::kXdot0) -= 1;
  jac.row(3) = state_jacobian.row(3);
  jac(3, it) -= gy;
  jac(3, L::kYdot0) -= 1;
  if (step_index < 0) return;
  const double per_v = 1 / problem.speed;
  jac(0, step_index) += xdot_f * per_v - 1;
  jac(1, step_index) += ydot_f * per_v;
  jac(2, step_index) += gx * per_v;
  jac(3, step_index) += gy * per_v;
}

Transcription::Transcription(const GaitProblem& problem, int segments) : impl_(std::make_unique<Impl>()) {
  ValidateProblem(problem);
  if (segments < 1 || problem.intervals % segments != 0) {
    throw std::invalid_argument("shooting segments = " + std::to_string(segments) +
                                ": must divide N = " + std::to_string(problem.intervals));
  }
  Impl& m = *impl_;
  m.problem = problem;
  m.segments = segments;
  m.n = L::size(problem.intervals) + 4 * (segments - 1) + (problem.free_step ? 1 : 0);
  if (problem.free_step) m.step_index = m.n - 1;
  m.cached_z.resize(m.n);
  m.values.cost_gradient.resize(m.n);
  m.values.equality.resize(4 * segments);
  m.values.equality_jacobian.resize(4 * segments, m.n);
  const int inequalities = problem.intervals + 1 + (problem.free_step ? 1 : 0);
  m.values.inequality.resize(inequalities);
  m.values.inequality_jacobian.resize(inequalities, m.n);
  m.state_jacobian.resize(4, m.n);
  m.next_jacobian.resize(4, m.n);
  m.work_gradient.resize(m.n);
  for (int k = 0; k <= problem.intervals; ++k) m.knot_fractions.push_back(problem.knot_fraction(k));
}

Transcription::~Transcription() = default;

const GaitProblem& Transcription::problem() const {
  return impl_->problem;
}
int Transcription::segments() const {
  return impl_->segments;
}
int Transcription::num_variables() const {
  return impl_->n;
}
int Transcription::step_index() const {
  return impl_->step_index;
}
int Transcription::num_inequalities() const {
  return static_cast<int>(impl_->values.inequality.size());
}

Eigen::VectorXd Transcription::lower_bounds() const {
  const GaitProblem& p = impl_->problem;
  Eigen::VectorXd lb(impl_->n);
  lb[L::kX0] = -kPositionBox;
  lb[L::kY0] = 0.0;
  lb[L::kXdot0] = -VelocityBox(p);
  lb[L::kYdot0] = -VelocityBox(p);
  lb.segment(L::kForce0, p.intervals + 1).setConstant(p.force_min);
  lb[L::stance_time(p.intervals)] = p.min_stance;
  for (int j = 1; j < impl_->segments; ++j) {
    lb.segment<4>(L::size(p.intervals) + 4 * (j - 1)) << -kPositionBox, 0.0, -VelocityBox(p), -VelocityBox(p);
  }
  if (impl_->step_index >= 0) lb[impl_->step_index] = p.step_min;
  return lb;
}

Eigen::VectorXd Transcription::upper_bounds() const {
  const GaitProblem& p = impl_->problem;
  Eigen::VectorXd ub(impl_->n);
  ub[L::kX0] = kPositionBox;
  ub[L::kY0] = kPositionBox;
  ub[L::kXdot0] = VelocityBox(p);
  ub[L::kYdot0] = VelocityBox(p);
  ub.segment(L::kForce0, p.intervals + 1).setConstant(p.force_max);
  ub[L::stance_time(p.intervals)] = p.longest_step_time();
  for (int j = 1; j < impl_->segments; ++j) {
    ub.segment<4>(L::size(p.intervals) + 4 * (j - 1)) << kPositionBox, kPositionBox, VelocityBox(p),
        VelocityBox(p);
  }
  if (impl_->step_index >= 0) ub[impl_->step_index] = p.step_max;
  return ub;
}

const TranscriptionValues& Transcription::Evaluate(const Eigen::Ref<const Eigen::VectorXd>& z) {
  Impl& m = *impl_;
  if (z.size() != m.n) {
    throw std::invalid_argument("decision vector has " + std::to_string(z.size()) + " entries, expected " +
                                std::to_string(m.n));
  }
  if (m.cached && std::memcmp(z.data(), m.cached_z.data(), sizeof(double) * m.n) == 0) return m.values;
  m.Compute(z);
  m.cached_z = z;
  m.cached = true;
  return m.values;
}

double Transcription::MaxViolation(const Eigen::Ref<const Eigen::VectorXd>& z) {
  const TranscriptionValues& v = Evaluate(z);
  double worst = v.equality.cwiseAbs().maxCoeff();
  worst = std::max(worst, v.inequality.maxCoeff());
  worst = std::max(worst, (lower_bounds() - z).maxCoeff());
  worst = std::max(worst, (z - upper_bounds()).maxCoeff());
  return std::max(worst, 0.0);
}

}  // namespace gaitopt
