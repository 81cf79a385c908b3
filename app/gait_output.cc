// What the subcommands that optimise write and print about a result: the record of a solve's
// options, the gait file with its answer, the printed summary and its warnings.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <iostream>
#include <optional>

#include "analytic/spring_mass.h"
#include "app/commands.h"
#include "app/internal.h"
#include "app/provenance.h"
#include "app/solver.h"

namespace gaitopt::cli {
namespace {

// The external solver's settings by name; empty for SLSQP, whose settings are ftol_rel, xtol_rel.
nlohmann::json SolverSettingsJson(const SolveOptions& o) {
  nlohmann::json settings = nlohmann::json::object();
  if (o.solver) {
    for (const auto& [name, value] : o.solver->settings) settings[name] = value;
    settings["slsqp_fallback_max_knots"] = o.slsqp_fallback_max_intervals;
    for (const auto& [name, value] : o.solver->user_options) settings["options"][name] = value;
  }
  return settings;
}

}  // namespace

nlohmann::json OptionsJson(const GaitProblem& p, const SolveOptions& o) {
  return {{"speed", p.speed},
          {"step", p.step_length},
          {"slope", p.slope},
          {"work_weights", {p.positive_work_weight, p.negative_work_weight}},
          {"knots", o.intervals},
          {"refine", o.refine_tol},
          {"max_knots", o.max_intervals},
          {"starts", o.starts},
          {"seed", o.seed},
          {"force_max", p.force_max},
          {"force_min", p.force_min},
          {"min_stance", p.min_stance},
          {"smoothing", p.smoothing},
          {"smoothing_speed", p.smoothing_speed},
          {"end_refinement", p.end_refinement},
          {"feasibility_tol", o.feasibility_tol},
          {"ftol_rel", o.ftol_rel},
          {"xtol_rel", o.xtol_rel},
          {"solver", SolverName(o)},
          {"solver_settings", SolverSettingsJson(o)}};
}

int ExitStatus(SolveStatus s) {
  switch (s) {
    case SolveStatus::kConverged: return kExitOk;
    case SolveStatus::kInfeasible: return kExitInfeasible;
    case SolveStatus::kFailed: return kExitFailed;
  }
  return kExitFailed;
}

namespace {

// printf into `os`, one line per call.
class LinePrinter {
 public:
  explicit LinePrinter(std::ostream& os) : os_(os) {}
  template <typename... Args>
  void operator()(const char* fmt, Args... args) {
    std::snprintf(line_, sizeof line_, fmt, args...);
    os_ << line_ << "\n";
  }

 private:
  std::ostream& os_;
  char line_[1024];
};

// The costs of a converged solve: C, C_w, the net work on a slope, the extrapolations.
void PrintCosts(const OptimizeResult& r, LinePrinter& out) {
  const GaitProblem& p = r.problem;
  out("  gait              %s  (flight %.3f, stance on arc %.3f, %d force pulse(s))",
      GaitLabelName(r.features.label), r.features.flight_fraction, r.features.pendular_fraction,
      r.features.force_pulses);
  if (p.rigid_tendon()) {
    out("  cost C            %.6f  (positive work %.6f, negative work %.6f)", r.trajectory.cost,
        r.trajectory.positive_work, r.trajectory.negative_work);
  } else {
    // The muscle's works, the spring's loading and unloading included (T13); the leg's beside them.
    out("  cost C            %.6f  (the muscle's: positive work %.6f, negative work %.6f)", r.trajectory.cost,
        r.trajectory.muscle_positive_work, r.trajectory.muscle_negative_work);
    out("  leg work          %.6f, %.6f  (positive, negative: the tendon, k = %g, does the difference)",
        r.trajectory.positive_work, r.trajectory.negative_work, p.tendon_stiffness);
  }
  if (!p.unweighted()) {
    out("  cost C_w          %.6f  (B1 C + B2 |W-|/D, B = %g, %g; |W-|/D = %.6f)", r.trajectory.cost_weighted,
        p.positive_work_weight, p.negative_work_weight, r.trajectory.cost_negative);
    if (r.cost_weighted_extrapolated_quadratic)
      out("  C_w,inf           %.6f  (1/n, 1/n2)", *r.cost_weighted_extrapolated_quadratic);
  }
  if (p.swing_cost > 0) {
    // The same for every gait of (V, D): it moves no optimum at a fixed D (docs/swing-cost.md).
    const double swing = p.swing_cost_per_distance();
    out("  swing cost        %.6f  (c f^k / V, c = %g, k = %g, f = V/D = %.4f)", swing, p.swing_cost,
        p.swing_exponent, p.speed / p.step_length);
    out("  objective         %.6f  (C_w + C_swing)", r.trajectory.cost_weighted + swing);
  }
  if (p.slope != 0) {
    // The periodic gait is raised by D sin G per step, all of it by the leg (docs/collisional.md, S2a).
    out("  net leg work      %.6f  (W+ + W-; D sin G = %.6f: the lift per step)",
        r.trajectory.positive_work + r.trajectory.negative_work, p.step_length * std::sin(p.slope));
  }
  // n = tau_s / h, the grid size the fits use (N on the even grid; T11 in docs/transcription.md).
  if (r.cost_extrapolated) out("  C_inf (1/n)       %.6f  (n = tau_s/h)", *r.cost_extrapolated);
  if (r.cost_extrapolated_quadratic) out("  C_inf (1/n, 1/n2) %.6f", *r.cost_extrapolated_quadratic);
  if (r.observed_order)
    out("  observed order    %.2f  (C - C_inf ~ n^-p on the three finest; 1 expected)", *r.observed_order);
}

// The analytic optimum `answer` is compared with: the level ground's collisional gaits, or the
// optimal cost on the slope.
struct AnalyticOptimum {
  std::optional<CollisionalGaits> level;
  std::optional<double> slope_cost;
};

// The slope's collisional gaits (docs/collisional.md, S3-S18).
AnalyticOptimum PrintSlopeAnalytic(const GaitProblem& p, LinePrinter& out) {
  const SlopeCollisionalGaits gaits = CollisionalOnSlope(p.speed, p.step_length, p.slope);
  AnalyticOptimum optimum;
  optimum.slope_cost = gaits.optimal_cost;
  if (gaits.walking) {
    const SlopeWalk& walk = *gaits.walking;
    out("  analytic walking  %.6f  (%s; |W-|/D %.6f)", walk.cost,
        walk.feasible              ? "feasible"
        : walk.pushoff_impulse < 0 ? "infeasible: the push-off would pull"
                                   : "infeasible",
        -walk.negative_work / p.step_length);
  } else {
    out("  analytic walking  none: V below the arc's slowest traverse at this slope");
  }
  out("  analytic running  %.6f", gaits.impulsive_running.cost);
  if (gaits.passive_walking.exists)
    out("  passive walking   at V = %.6f (no push-off; C = 0 there)", *gaits.passive_walking.speed);
  out("  analytic optimum  %.6f  (%s: the cheapest collisional gait on the slope)", gaits.optimal_cost,
      GaitLabelName(gaits.optimal));
  if (gaits.pendular_running && !gaits.pendular_running->complete)
    out("                    (an upper bound: the pendular family's continuation stopped early, S16)");
  out("  lower bound       %.6f  (max(0, sin G), S2b)", std::max(0.0, std::sin(p.slope)));
  return optimum;
}

AnalyticOptimum PrintLevelAnalytic(const GaitProblem& p, LinePrinter& out) {
  AnalyticOptimum optimum;
  std::optional<CollisionalGaits>& analytic = optimum.level;
  try {
    const CollisionalWalk walk = InvertedPendulumWalk(p.speed, p.step_length);
    out("  analytic walking  %.6f  (%s)", walk.cost,
        walk.feasible ? "feasible" : "infeasible: leg would pull");
  } catch (const std::invalid_argument&) {
    out("  analytic walking  none: V below the closed-form arc time's range (about D/30)");
  }
  out("  analytic running  %.6f", ImpulsiveRunCost(p.speed, p.step_length));
  try {
    analytic = Collisional(p.speed, p.step_length);
  } catch (const std::invalid_argument&) {
  }
  if (analytic) {
    // The cheapest collisional gait, the optimum of the pendular family over its angle phi: the
    // number C_inf converges to (docs/collisional.md).
    out("  analytic optimum  %.6f  (%s, phi = %.4f rad: the optimal collisional gait)",
        analytic->optimal_cost, GaitLabelName(analytic->optimal), analytic->pendular_running.angle);
  } else {
    out("  analytic optimum  none: V below the closed-form arc time's range (about D/30)");
  }
  return optimum;
}

}  // namespace

// Its muscle does no work, so that C = 0 is the optimum where it exists (docs/tendon.md).
nlohmann::json SpringMassJson(const OptimizeResult& r) {
  const std::optional<SpringMassGait>& g = r.spring_mass;
  if (!g) return nullptr;
  return {{"rest_length", g->rest_length},
          {"stance_time", g->stance_time},
          {"flight_time", g->flight_time},
          {"peak_force", g->peak_force},
          {"leg_positive_work", g->leg_positive_work},
          {"cost", 0.0}};
}

void PrintSummary(const OptimizeResult& r, std::ostream& os) {
  const GaitProblem& p = r.problem;
  int iterations = 0;
  for (const SolveRecord& s : r.solves) iterations += s.evaluations;
  const SolveRecord& reported = r.solves[r.solve_index];
  LinePrinter out(os);
  char slope[48] = "";
  if (p.slope != 0) std::snprintf(slope, sizeof slope, ", slope G = %g rad", p.slope);
  if (p.end_refinement > 0) {
    out("V = %g, D = %g%s, N = %d (finest, end refinement %d), %zu solves", p.speed, p.step_length, slope,
        p.intervals, p.end_refinement, r.solves.size());
  } else {
    out("V = %g, D = %g%s, N = %d (finest, even grid), %zu solves", p.speed, p.step_length, slope,
        p.intervals, r.solves.size());
  }
  out("  status            %s  (%s: %s, start %s)", SolveStatusName(r.status), reported.solver.c_str(),
      reported.solver_result.c_str(), StartKindName(reported.start));
  if (const std::optional<std::string> fallback = SolverFallbackSentence(r))
    out("  solver fallback   %s", fallback->c_str());
  out("  max violation     %.3g", r.max_violation);
  if (r.status == SolveStatus::kConverged) {
    PrintCosts(r, out);
  } else {
    out("  cost C            none: the solve did not converge to a feasible gait");
  }
  AnalyticOptimum optimum = p.slope != 0 ? PrintSlopeAnalytic(p, out) : PrintLevelAnalytic(p, out);
  if (!p.rigid_tendon()) {
    // The collisional gaits above are the rigid leg's: no bound on, nor limit of, the muscle's cost.
    out("                    (the rigid leg's; with the tendon the muscle's cost has none of them as its "
        "limit)");
    optimum = {};
    const nlohmann::json bounce = SpringMassJson(r);
    if (bounce.is_null()) {
      out("  spring-mass gait  none found at this (V, D, k) (level ground, fixed step)");
    } else {
      out("  spring-mass gait  C = 0  (L0 = %.3f, stance %.4f, flight %.4f, peak force %.3f: no muscle work)",
          bounce["rest_length"].get<double>(), bounce["stance_time"].get<double>(),
          bounce["flight_time"].get<double>(), bounce["peak_force"].get<double>());
    }
  }
  const std::optional<CollisionalGaits>& analytic = optimum.level;
  const std::optional<double>& slope_optimum = optimum.slope_cost;
  if (r.status == SolveStatus::kConverged) {
    const CostAnswer answer = AnswerCost(r);
    char error[48] = "";
    if (answer.estimated_error)
      std::snprintf(error, sizeof error, " ± %.1e", *answer.estimated_error);
    else
      std::snprintf(error, sizeof error, " (no estimated error)");
    char versus[96] = "";
    if (analytic) {
      std::snprintf(versus, sizeof versus, "  (%+.1e relative to the analytic optimum)",
                    answer.value / analytic->optimal_cost - 1);
    } else if (slope_optimum) {
      std::snprintf(versus, sizeof versus, "  (%+.1e relative to the analytic optimum)",
                    (answer.value - *slope_optimum) / CostErrorScale(*slope_optimum, p.slope));
    }
    out("  answer            %s %.6f%s%s", answer.source, answer.value, error, versus);
    if (p.free_step) PrintFreeStep(r, os);
    PrintBasins(r, os);
  }
  out("  iterations        %d  (%s, all solves)", iterations,
      r.options.solver ? "IPOPT iterations, and SLSQP's objective evaluations where it fell back"
                       : "objective evaluations");
  out("  time              %.3f s", r.seconds);
}

// The gait file of `r` (docs/gait-file.md) with "the answer" (AnswerCost; its fallbacks are among
// the warnings) next to the analytic optimum, and the warnings of OptimizeWarnings.
nlohmann::json GaitJson(const OptimizeResult& r, nlohmann::json provenance,
                        const std::vector<std::string>& warnings) {
  nlohmann::json j = GaitFileToJson(MakeGaitFile(r, std::move(provenance)));
  const CostAnswer answer = AnswerCost(r);
  nlohmann::json optimum = nullptr;
  try {
    const GaitProblem& p = r.problem;
    // The collisional gaits are the rigid leg's: not this model's optimum with a series tendon.
    if (!p.rigid_tendon()) throw std::invalid_argument("series tendon");
    if (p.slope != 0) {
      const SlopeCollisionalGaits a = CollisionalOnSlope(p.speed, p.step_length, p.slope);
      optimum = {
          {"gait", GaitLabelName(a.optimal)},
          {"cost", a.optimal_cost},
          {"relative_error", (answer.value - a.optimal_cost) / CostErrorScale(a.optimal_cost, p.slope)}};
    } else {
      const CollisionalGaits a = Collisional(p.speed, p.step_length);
      optimum = {{"gait", GaitLabelName(a.optimal)},
                 {"cost", a.optimal_cost},
                 {"relative_error", answer.value / a.optimal_cost - 1}};
    }
  } catch (const std::invalid_argument&) {
  }
  j["answer"] = {
      {"cost", answer.value},
      {"source", answer.source},
      {"estimated_error", answer.estimated_error ? nlohmann::json(*answer.estimated_error) : nullptr},
      {"optimal_collisional", optimum},
      // The answer of the whole objective: C_w's by the same rules, plus the swing cost, exact.
      {"objective", AnswerObjective(r)}};
  if (r.problem.free_step) j["free_step"] = FreeStepJson(r);
  if (!r.problem.rigid_tendon()) j["spring_mass"] = SpringMassJson(r);
  j["basins"] = BasinsJson(r);
  j["basin_gap"] = BasinGapJson(r);
  j["active_bounds"] = ActiveBoundsJson(r);
  j["warnings"] = warnings;
  return j;
}

// Writes each warning to stderr as one line.
void PrintWarnings(const std::vector<std::string>& warnings, const char* what) {
  for (const std::string& w : warnings) std::cerr << "gaitopt: warning: " << what << w << "\n";
}

nlohmann::json OptimizeGaitJson(const OptimizeResult& result, const std::string& command_line) {
  return GaitJson(result, MakeProvenance(command_line, OptionsJson(result.problem, result.options)),
                  OptimizeWarnings(result));
}

}  // namespace gaitopt::cli
