// "The answer" of a multi-grid solve and what a user must read before trusting it.
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "optimize/internal.h"
#include "optimize/optimize.h"

namespace gaitopt {

CostAnswer AnswerCost(double finest_cost, std::optional<double> cost_extrapolated,
                      std::optional<double> cost_extrapolated_quadratic) {
  CostAnswer a;
  if (cost_extrapolated_quadratic) {
    a.value = *cost_extrapolated_quadratic;
    a.source = "C_inf (quadratic)";
    if (cost_extrapolated) a.estimated_error = std::abs(*cost_extrapolated_quadratic - *cost_extrapolated);
  } else if (cost_extrapolated) {
    a.value = *cost_extrapolated;
    a.source = "C_inf (linear)";
  } else {
    a.value = finest_cost;
    a.source = "C (finest grid)";
  }
  return a;
}

CostAnswer AnswerCost(const OptimizeResult& result) {
  return AnswerCost(result.trajectory.cost, result.cost_extrapolated, result.cost_extrapolated_quadratic);
}

std::vector<std::string> OptimizeWarnings(const OptimizeResult& result) {
  std::vector<std::string> warnings;
  const GaitProblem& p = result.problem;
  if (result.status != SolveStatus::kConverged) return warnings;
  const CostAnswer answer = AnswerCost(result);
  const double error = answer.estimated_error.value_or(0.0);
  const std::optional<CollisionalGaits> analytic = LeastWorkLimit(p);
  const double optimum = analytic ? analytic->optimal_cost : 0.0;
  const double below = optimum - answer.value;
  if (analytic && below > error + 1e-9 * optimum) {
    char estimate[64] = "none (fewer than three grids converged)";
    if (answer.estimated_error) std::snprintf(estimate, sizeof estimate, "%.2g (relative)", error / optimum);
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s %.6f lies %.2g (relative) below the optimal collisional gait (%s, %.6f), more than its "
                  "estimated error %s: the grids are not yet asymptotic; refine them (--refine, --max-knots) "
                  "before trusting it",
                  answer.source, answer.value, below / optimum, GaitLabelName(analytic->optimal), optimum,
                  estimate);
    warnings.emplace_back(text);
  }
  // Refinement asked for, but stopped before the two fits agreed.
  const double tol = result.options.refine_tol;
  if (tol > 0 && answer.estimated_error && error > tol * CostErrorScale(answer.value, p.slope)) {
    char text[512];
    std::snprintf(
        text, sizeof text,
        "the estimated error of %s, %.2g (relative), is above the refinement tolerance %.2g: the "
        "refinement stopped at N = %d (the finest allowed is %d; a finer grid may not have converged)",
        answer.source, error / CostErrorScale(answer.value, p.slope), tol, p.intervals,
        result.options.max_intervals);
    warnings.emplace_back(text);
  }
  return warnings;
}

}  // namespace gaitopt
