// What `optimize --free-step` prints and writes beside the fixed step's: the D it found against the
// analytic free step's, and the answer of the objective it minimised (docs/swing-cost.md).
#include <cmath>
#include <cstdio>
#include <optional>

#include "app/internal.h"

namespace gaitopt::cli {
void PrintFreeStep(const OptimizeResult& r, std::ostream& os) {
  const GaitProblem& p = r.problem;
  const std::optional<FreeStepGaits>& analytic = r.free_step_analytic;
  char line[512];
  char versus[160] = "";
  if (analytic) {
    std::snprintf(versus, sizeof versus, "; analytic D* %.6f, %s", analytic->optimum.step_length,
                  GaitLabelName(analytic->optimum.gait));
  }
  std::snprintf(line, sizeof line, "  free step         D = %.6f in [%g, %g]%s%s\n", p.step_length,
                p.step_min, p.step_max, versus,
                StepOnLowerBound(p)   ? " (on the lower bound)"
                : StepOnUpperBound(p) ? " (on the upper bound)"
                                      : "");
  os << line;
  const CostAnswer& a = *r.answer_objective;
  char error[48] = " (no estimated error)";
  if (a.estimated_error) std::snprintf(error, sizeof error, " ± %.1e", *a.estimated_error);
  versus[0] = '\0';
  if (analytic) {
    std::snprintf(versus, sizeof versus, "  (%+.1e relative to the analytic optimum %.6f)",
                  (a.value - analytic->optimum.cost) / CostErrorScale(analytic->optimum.cost, p.slope),
                  analytic->optimum.cost);
  }
  std::snprintf(line, sizeof line, "  objective answer  %s %.6f%s%s\n", a.source, a.value, error, versus);
  os << line;
}

nlohmann::json FreeStepJson(const OptimizeResult& r) {
  const GaitProblem& p = r.problem;
  nlohmann::json j = {{"bounds", {p.step_min, p.step_max}},
                      {"step", p.step_length},
                      {"at_lower_bound", StepOnLowerBound(p)},
                      {"at_upper_bound", StepOnUpperBound(p)}};
  if (r.answer_objective) {
    const CostAnswer& a = *r.answer_objective;
    j["answer"] = {{"objective", a.value},
                   {"source", a.source},
                   {"estimated_error", a.estimated_error ? nlohmann::json(*a.estimated_error) : nullptr}};
  }
  const std::optional<FreeStepGaits>& analytic = r.free_step_analytic;
  j["analytic"] = nullptr;
  if (analytic) {
    const auto choice = [](const FreeStepChoice& c) {
      return nlohmann::json{{"gait", GaitLabelName(c.gait)},
                            {"step", c.step_length},
                            {"objective", c.cost},
                            {"cost", c.cost_work},
                            {"cost_swing", c.cost_swing}};
    };
    j["analytic"] = choice(analytic->optimum);
    if (r.answer_objective) {
      j["analytic"]["relative_error"] = (r.answer_objective->value - analytic->optimum.cost) /
                                        CostErrorScale(analytic->optimum.cost, p.slope);
    }
    j["analytic"]["step_error"] = p.step_length - analytic->optimum.step_length;
  }
  return j;
}

}  // namespace gaitopt::cli
