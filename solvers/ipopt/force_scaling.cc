// The force scaling of IPOPT's warm starts of impulsive gaits (docs/transcription.md, "Warm starts
// of impulsive gaits"): the variables' scales, IPOPT's gradient rule for the rows in them, and the
// options that go with them.
#include "solvers/ipopt/force_scaling.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include "solvers/ipopt/ipopt_options.h"
#include "transcription/multiple_shooting.h"

namespace gaitopt {

// IPOPT's gradient-based scaling (its default nlp_scaling_method, with its default
// nlp_scaling_max_gradient 100 and nlp_scaling_min_value 1e-8), computed as IPOPT would on the
// problem in the scaled variables x~ = d x: the objective and each constraint row scaled down to a
// largest gradient of 100 at the start, where it is larger. With d = 1 it is IPOPT's own.
void GradientBasedScaling(SparseNlp& nlp, const Eigen::VectorXd& start, const std::vector<double>& d,
                          Ipopt::Number& obj_scaling, Ipopt::Index m, Ipopt::Number* g_scaling) {
  static constexpr double kMaxGradient = 100, kMinValue = 1e-8;
  const auto scale = [](double largest) {
    return largest > kMaxGradient ? std::max(kMinValue, kMaxGradient / largest) : 1.0;
  };
  Eigen::VectorXd gradient(start.size());
  nlp.CostGradient(start, gradient);
  double largest = 0;
  for (int i = 0; i < gradient.size(); ++i) largest = std::max(largest, std::abs(gradient[i] / d[i]));
  obj_scaling = scale(largest);
  std::vector<double> jacobian(nlp.jacobian_rows().size());
  nlp.JacobianValues(start, jacobian.data());
  std::vector<double> row_largest(m, 0.0);
  for (size_t e = 0; e < jacobian.size(); ++e) {
    double& r = row_largest[nlp.jacobian_rows()[e]];
    r = std::max(r, std::abs(jacobian[e] / d[nlp.jacobian_cols()[e]]));
  }
  for (Ipopt::Index j = 0; j < m; ++j) g_scaling[j] = scale(row_largest[j]);
}

// The scaling of a warm start's force variables, for IPOPT's user-scaling: empty where IPOPT's own
// scaling stands. A stance of tau_s carries the weight over the step period T = D/V with forces of
// T/tau_s body weights on average, and an interval h_k moves the state by about h_k F: where the
// stance is short (impulsive running at tau_s = epsilon, T/tau_s ~ 300 at (1.5, 0.5)), the forces
// are numbers of 1e3-1e5 whose columns of the Jacobian and the Hessian are tiny beside the knot
// states'. IPOPT's inertia correction adds delta I to the Hessian, which then dominates the force
// block, and the corrected steps move the forces by their gradient over delta, 1e3-1e5 at a time
// (docs/transcription.md, "Warm starts of impulsive gaits"). In units of their mean, F~ = F tau_s/T,
// the forces are O(1) again. Applied where tau_s/T is below `below` (a stance shorter than that
// fraction of the period).
std::vector<double> ForceScaling(const GaitProblem& problem, const Eigen::VectorXd& w0, double below) {
  const int n = problem.intervals;
  const double fraction = w0[ShootingLayout::stance_time(n)] / (StepLengthOf(problem, w0) / problem.speed);
  if (!(fraction > 0 && fraction < below)) return {};
  std::vector<double> d(w0.size(), 1.0);
  for (int k = 0; k <= n; ++k) d[ShootingLayout::force(k)] = fraction;
  return d;
}

// Gives IPOPT the force scaling (ForceScaling, not empty) of a warm start: user-scaling, and a
// tolerance tol/d. IPOPT's test is on the scaled problem, where a force's dual infeasibility is
// its unscaled one over d: tol asks of the forces d times what it asked unscaled, below the
// integration's noise (at (1.8, 1.2), N = 64, the solve then stalled for 87 iterations at a point
// it had reached in 7), and tol/d asks what it did. The knot states and tau_s are then held to
// 1/d of their former tolerance only (unscaled stationarity ~1e-11/d, a few 1e-9), so that IPOPT's
// success is judged by our own unscaled KKT residuals, as a stall is (SolveOnce); IPOPT's
// unscaled complementarity is held to what that judge asks. Called after SetOptions: the tol it
// divides is the user's where one was given, and the user's other options are set again last.
void UseForceScaling(Ipopt::IpoptApplication& app, const std::vector<double>& scaling,
                     const IpoptOptions& options) {
  const double d = *std::min_element(scaling.begin(), scaling.end());
  double tol = options.tol;
  app.Options()->GetNumericValue("tol", tol, "");
  app.Options()->SetStringValue("nlp_scaling_method", "user-scaling");
  app.Options()->SetNumericValue("tol", tol / d);
  app.Options()->SetNumericValue("compl_inf_tol", options.stall_complementarity_tol);
  for (const auto& [name, value] : options.extra) {
    if (name != "tol") SetOption(app, name, value, true);
  }
}

// Undoes UseForceScaling for the restarts of a stalled solve, which start near the optimum: IPOPT's
// own scaling, tol and compl_inf_tol (ours or the user's) again.
void DropForceScaling(Ipopt::IpoptApplication& app, const IpoptOptions& options) {
  app.Options()->SetStringValue("nlp_scaling_method", "gradient-based");
  app.Options()->SetNumericValue("tol", options.tol);
  app.Options()->SetNumericValue("compl_inf_tol", 1e-4);  // IPOPT's default
  for (const auto& [name, value] : options.extra) SetOption(app, name, value, true);
}

}  // namespace gaitopt
