// Open-loop stability of a replayed gait: the Jacobian of the step-to-step map at its periodic
// touchdown state and its eigenvalues (docs/mujoco.md).
#include "sim/floquet.h"

#include <Eigen/Eigenvalues>
#include <algorithm>
#include <complex>
#include <vector>

namespace gaitopt::sim {
namespace {

using L = DecisionLayout;

// Trivial multiplier first (closest to 1), the rest by decreasing modulus.
std::vector<std::complex<double>> SortedMultipliers(const Eigen::Matrix4d& jacobian) {
  const Eigen::EigenSolver<Eigen::Matrix4d> eig(jacobian);
  std::vector<std::complex<double>> mu(eig.eigenvalues().data(), eig.eigenvalues().data() + 4);
  std::sort(mu.begin(), mu.end(), [](auto a, auto b) { return std::abs(a) > std::abs(b); });
  const auto trivial = std::min_element(mu.begin(), mu.end(),
                                        [](auto a, auto b) { return std::abs(a - 1.0) < std::abs(b - 1.0); });
  std::rotate(mu.begin(), trivial, trivial + 1);
  return mu;
}

}  // namespace

void FloquetAnalysis(const StepSimulator& step, const Eigen::Ref<const Eigen::VectorXd>& z,
                     double perturbation, double neutral_tolerance, ReplayReport* report, int* warnings) {
  // Central differences of the one-step map at the periodic orbit.
  const Eigen::Vector4d s0(z[L::kX0], z[L::kY0], z[L::kXdot0], z[L::kYdot0]);
  Eigen::Matrix4d jacobian;
  for (int j = 0; j < 4; ++j) {
    Eigen::Vector4d plus = s0, minus = s0;
    plus[j] += perturbation;
    minus[j] -= perturbation;
    jacobian.col(j) = (step.Map(plus, warnings) - step.Map(minus, warnings)) / (2 * perturbation);
  }
  report->monodromy = jacobian;
  report->floquet_multipliers = SortedMultipliers(jacobian);
  // A perturbation of the touchdown state grows by the largest non-trivial |multiplier| per step.
  report->growth_per_step = std::abs(report->floquet_multipliers[1]);
  report->stability = report->growth_per_step > 1 + neutral_tolerance   ? Stability::kUnstable
                      : report->growth_per_step < 1 - neutral_tolerance ? Stability::kStable
                                                                        : Stability::kNeutral;
}

}  // namespace gaitopt::sim
