// What a user must read before trusting a multi-grid solve's answer (docs/optimizing.md, "The
// answer and its error"): the solver's fallbacks, the answer's fallbacks, an answer below the
// analytic optimum, a refinement that stopped short, and a free step on its bound.
#include <cmath>
#include <cstdio>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "optimize/internal.h"
#include "optimize/optimize.h"

namespace gaitopt {
namespace {

// A free step's D this close to a bound (relative) lies on it.
constexpr double kOnStepBound = 1e-6;

}  // namespace

bool StepOnLowerBound(const GaitProblem& p) {
  return p.free_step && p.step_length <= p.step_min * (1 + kOnStepBound);
}

bool StepOnUpperBound(const GaitProblem& p) {
  return p.free_step && p.step_length >= p.step_max * (1 - kOnStepBound);
}

std::optional<std::string> SolverFallbackSentence(const OptimizeResult& r) {
  if (!r.options.solver) return std::nullopt;
  const std::string& name = r.options.solver->name;
  int failed = 0, taken_over = 0;
  std::set<int> grids;
  for (const SolveRecord& s : r.solves) {
    if (s.solver == name) {
      failed += s.status != SolveStatus::kConverged;
    } else {
      ++taken_over;
      grids.insert(s.intervals);
    }
  }
  // Said where it matters: a grid's best, or the reported solve, is SLSQP's.
  bool matters = r.solve_index >= 0 && r.solves[r.solve_index].solver != name;
  for (const int best : r.best_per_grid) matters |= best >= 0 && r.solves[best].solver != name;
  if (taken_over == 0 || !matters) return std::nullopt;
  std::string list;
  for (const int n : grids) list += (list.empty() ? "" : ", ") + std::to_string(n);
  const bool reported = r.solve_index >= 0 && r.solves[r.solve_index].solver != name;
  char text[512];
  std::snprintf(
      text, sizeof text,
      "%s failed on %d of its solves and SLSQP took over %d (N = %s), a grid's best among them; %s; "
      "check the --ipopt-option settings, or use --solver slsqp",
      name.c_str(), failed, taken_over, list.c_str(),
      reported ? "SLSQP's solve is reported" : ("the reported solve is " + name + "'s").c_str());
  return std::string(text);
}

std::vector<std::string> OptimizeWarnings(const OptimizeResult& result) {
  std::vector<std::string> warnings;
  const GaitProblem& p = result.problem;
  if (std::optional<std::string> fallback = SolverFallbackSentence(result)) warnings.push_back(*fallback);
  if (result.status != SolveStatus::kConverged) return warnings;
  // With the free step, the objective's answer: what the solve minimised, whose lower bound is the
  // analytic free step's optimum (compression only, level ground, as the fixed step's).
  const CostAnswer answer = p.free_step ? *result.answer_objective : AnswerCost(result);
  for (const std::string& s : answer.fallbacks) warnings.push_back(s);
  const double error = answer.estimated_error.value_or(0.0);
  std::optional<CollisionalGaits> analytic;
  if (!p.free_step) analytic = LeastWorkLimit(p);
  std::optional<FreeStepGaits> free_step;
  if (p.free_step && p.force_min >= 0 && p.slope == 0) free_step = result.free_step_analytic;
  const double optimum = analytic ? analytic->optimal_cost : free_step ? free_step->optimum.cost : 0.0;
  const GaitLabel optimal = analytic    ? analytic->optimal
                            : free_step ? free_step->optimum.gait
                                        : GaitLabel::kOther;
  const double below = optimum - answer.value;
  if ((analytic || free_step) && below > error + 1e-9 * optimum) {
    char estimate[64] = "none (fewer than two grids converged)";
    if (answer.estimated_error) std::snprintf(estimate, sizeof estimate, "%.2g (relative)", error / optimum);
    char text[512];
    std::snprintf(text, sizeof text,
                  "%s %.6f lies %.2g (relative) below the optimal collisional gait (%s, %.6f), more than its "
                  "estimated error %s: the grids are not yet asymptotic; refine them (--refine, --max-knots) "
                  "before trusting it",
                  answer.source, answer.value, below / optimum, GaitLabelName(optimal), optimum, estimate);
    warnings.emplace_back(text);
  }
  // The free step on a bound: the swing cost did not choose D, the bound did.
  if (StepOnLowerBound(p) || StepOnUpperBound(p)) {
    const bool lower = StepOnLowerBound(p);
    char text[512];
    std::snprintf(text, sizeof text,
                  "the step length found, D = %.6g, lies on the free step's %s bound %g: the swing cost "
                  "(c = %g, k = %g) %s; %s",
                  p.step_length, lower ? "lower" : "upper", lower ? p.step_min : p.step_max, p.swing_cost,
                  p.swing_exponent,
                  lower ? "is too small to choose a step, the work alone falling with D"
                        : "makes longer steps cheaper still",
                  lower ? "raise c or lower A in --free-step A:B" : "raise B in --free-step A:B (below 2)");
    warnings.emplace_back(text);
  }
  // Refinement asked for, but stopped before the answer's error came under the tolerance.
  const double tol = result.options.refine_tol;
  // The bounds' effects (added to the error, and named above) are not the refinement's to reduce.
  double series_error = error;
  if (ForceBoundActive(result) && result.force_bound && result.force_bound->resolved)
    series_error -= std::abs(result.force_bound->cost_change);
  if (StanceBoundActive(result) && result.stance_bound && result.stance_bound->resolved)
    series_error -= std::abs(result.stance_bound->cost_change);
  // With a series tendon the scale is at least the leg's W+ / D (a spring-mass gait's C is near 0).
  double scale = CostErrorScale(answer.value, p.slope);
  if (!p.rigid_tendon()) scale = std::max(scale, result.trajectory.positive_work / p.step_length);
  if (tol > 0 && answer.estimated_error && series_error > tol * scale) {
    char text[512];
    std::snprintf(
        text, sizeof text,
        "the estimated error of %s, %.2g (relative), is above the refinement tolerance %.2g with the "
        "finest grid at N = %d (the finest allowed is %d; a finer grid may not have converged): raise "
        "--max-knots or add finer grids to --knots",
        answer.source, series_error / scale, tol, p.intervals, result.options.max_intervals);
    warnings.emplace_back(text);
  }
  return warnings;
}

}  // namespace gaitopt
