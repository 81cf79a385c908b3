// DIR/report.md of `gaitopt run`: the canonical gaits' table, the figures and the map's line.
#include <algorithm>
#include <cmath>
#include <complex>
#include <cstdio>
#include <sstream>
#include <string>
#include <vector>

#include "app/internal.h"
#include "app/provenance.h"
#include "app/solver.h"
#include "build_info.h"

namespace gaitopt::cli {
namespace {

std::string Fmt(const char* f, double v) {
  char out[64];
  std::snprintf(out, sizeof out, f, v);
  return std::string(out);
}

// The title, the command and the versions, and the paragraph above the table.
void WriteIntroduction(std::ostream& md, const RunArgs& args, const std::string& command_line,
                       const SolveOptions& options) {
  md << "# gaitopt run\n\n"
     << "Srinivasan & Ruina (Nature 2006): least-work gaits of a point mass on a massless leg. Units m = g = "
        "l_max = 1.\n\n"
     << "Command: `" << command_line << "`; git revision `" << GAITOPT_GIT_REVISION
     << "`; versions: " << LibraryVersions().dump() << "\n\n"
     << "Solver: " << SolverName(options)
     << (options.solver ? " (IPOPT on the sparse multiple-shooting form; SLSQP where it fell back)"
                        : " (NLopt SLSQP on the paper's single shooting)")
     << "\n\n"
     << "## The gaits\n\n"
     << "The walk, the pendular run and the impulsive run at one point well inside each region of the "
        "paper's "
        "Fig. 3";
  if (args.slope != 0) md << ", on the slope G = " << args.slope << " rad";
  if (args.slope_gaits != 0) {
    md << "; and the walk at the same (V, D) uphill and downhill, G = ±" << std::abs(args.slope_gaits)
       << " rad (docs/collisional.md, \"On a slope\"): on a slope the leg's net work per step is D sin G "
          "(S2a), "
          "and downhill the walk may need no positive work at all (S17)";
  }
}

// The table's header, with the C_w column where the weights are not the paper's.
void WriteTableHeader(std::ostream& md, bool weighted) {
  md << ".\n\n"
     << "| gait (V, D) | found | status | C at the finest N | the answer (± its estimated error) | analytic "
        "optimum | answer vs optimum | net leg work per step (D sin G) |"
     << (weighted ? " C_w (the answer's fit) |" : "")
     << " MuJoCo C | periodicity residual | Floquet multipliers (first: free position) | video | still | "
        "files |\n"
     << "|---|---|---|---|---|---|---|---|" << (weighted ? "---|" : "") << "---|---|---|---|---|---|\n";
}

// The analytic optimum's label: where the optimum reaches the lower bound max(0, sin G) of S2b
// (docs/collisional.md, S19) the label is not determined, and the gaits whose cost is the bound
// tie there: named as such, not as the one CollisionalOnSlope happened to pick.
std::string OptimumLabel(const CollisionalGaits& a, double slope) {
  if (!a.optimum_at_lower_bound) return GaitLabelName(a.optimal);
  const double bound = std::max(0.0, std::sin(slope));
  const auto at_bound = [&](double cost) {
    return std::isfinite(cost) && cost - bound <= 1e-9 * CostErrorScale(a.optimal_cost, slope);
  };
  std::vector<std::string> tied;
  if (at_bound(a.walking.cost)) tied.push_back("walking");
  if (a.pendular_running.feasible && at_bound(a.pendular_running.cost)) tied.push_back("pendular running");
  if (at_bound(a.impulsive_running)) tied.push_back("impulsive running");
  std::string who = "the collisional gaits";
  if (tied.size() == 2) who = tied[0] + " and " + tied[1];
  if (tied.size() == 3) who = tied[0] + ", " + tied[1] + " and " + tied[2];
  return who + " tie at the lower bound " + (slope > 0 ? "sin G" : "max(0, sin G) = 0");
}

// One gait's row of the table.
void WriteGaitRow(std::ostream& md, const std::string& name, const OptimizeResult& r,
                  const std::optional<sim::ReplayReport>& replay, bool weighted) {
  const GaitProblem& p = r.problem;
  const CollisionalGaits analytic = AnalyticOptimum(p.speed, p.step_length, p.slope);
  const double optimal_cost = analytic.optimal_cost;
  const bool ok = r.status == SolveStatus::kConverged;
  std::string mu = "–";
  if (replay) {
    mu.clear();
    for (const auto& m : replay->floquet_multipliers)
      mu += (mu.empty() ? "" : ", ") + Fmt("%.3g", std::abs(m));
  }
  // The answer as `optimize` prints it (AnswerCost, docs/optimizing.md, "The answer and its error").
  const CostAnswer answer = AnswerCost(r);
  std::string answer_cell = "–", versus = "–", net_work = "–", weighted_cell = "–";
  if (ok) {
    answer_cell = Fmt("%.6f", answer.value);
    if (answer.estimated_error) answer_cell += Fmt(" ± %.1e", *answer.estimated_error);
    answer_cell += std::string(" (") + answer.source + ")";
    versus = Fmt("%+.1e", (answer.value - optimal_cost) / CostErrorScale(optimal_cost, p.slope));
    // Rounding leaves |W+ + W-| ~ 1e-17 on level ground: shown as 0, not as -0.000000.
    const double net = r.trajectory.positive_work + r.trajectory.negative_work;
    net_work =
        Fmt("%.6f", std::abs(net) < 5e-7 ? 0.0 : net) + Fmt(" (%.6f)", p.step_length * std::sin(p.slope));
    weighted_cell = Fmt("%.6f", AnswerCostWeighted(r).value);
  }
  std::string where = Fmt("%g", p.speed) + ", " + Fmt("%g", p.step_length);
  if (p.slope != 0) where += ", G = " + Fmt("%+g", p.slope);
  md << "| " << name << " (" << where << ") | " << (ok ? GaitLabelName(r.features.label) : "–") << " | "
     << SolveStatusName(r.status) << " | "
     << (ok ? Fmt("%.6f", r.trajectory.cost) + " (N = " + std::to_string(p.intervals) + ")" : "–") << " | "
     << answer_cell << " | " << Fmt("%.6f", optimal_cost) << " (" << OptimumLabel(analytic, p.slope) << ") | "
     << versus << " | " << net_work << " | " << (weighted ? weighted_cell + " | " : "")
     << (replay ? Fmt("%.6f", replay->cost_mujoco) : "–") << " | "
     << (replay ? Fmt("%.1e", replay->periodicity_residual) : "–") << " | " << mu << " | "
     << (ok ? "[mp4](" + name + ".mp4)" : "–") << " | " << (ok ? "![](" + name + ".png)" : "–")
     << " | [gait](" << name << ".json), [replay](" << name << ".replay.json) |\n";
}

// The chosen gait's paragraph: the free step's D and objective against the analytic free step's.
void WriteChosenGait(std::ostream& md, const std::string& name, const OptimizeResult& r,
                     const std::optional<sim::ReplayReport>& replay) {
  const GaitProblem& p = r.problem;
  md << "\n## The chosen gait\n\n"
     << Fmt("At V = %g with the step free in ", p.speed) << Fmt("[%g, ", p.step_min)
     << Fmt("%g] and a leg-swing ", p.step_max) << Fmt("cost c = %g, ", p.swing_cost)
     << Fmt("k = %g (docs/swing-cost.md): ", p.swing_exponent);
  if (r.status != SolveStatus::kConverged || !r.answer_objective) {
    md << "the solve " << SolveStatusName(r.status) << ".\n";
    return;
  }
  const CostAnswer& a = *r.answer_objective;
  md << GaitLabelName(r.features.label) << Fmt(" at D = %.6f", p.step_length)
     << Fmt(", objective C_w + C_swing = %.6f", a.value)
     << (a.estimated_error ? Fmt(" ± %.1e", *a.estimated_error) : std::string(" (no estimated error)"));
  if (r.free_step_analytic) {
    const FreeStepChoice& c = r.free_step_analytic->optimum;
    md << "; the analytic free step chooses " << GaitLabelName(c.gait) << Fmt(" at D* = %.6f", c.step_length)
       << Fmt(" with %.6f", c.cost)
       << Fmt(" (%+.1e relative)", (a.value - c.cost) / CostErrorScale(c.cost, p.slope));
  }
  md << (replay ? Fmt("; MuJoCo's periodicity residual %.1e", replay->periodicity_residual) : std::string())
     << ". [mp4](" << name << ".mp4), ![](" << name << ".png), [gait](" << name << ".json), [replay](" << name
     << ".replay.json)\n";
}

// The tendon gait's paragraph: the muscle's answer, the spring's share of the leg's work, the
// spring-mass gait of zero muscle work, MuJoCo's own muscle work (docs/tendon.md).
void WriteTendonGait(std::ostream& md, const std::string& name, const OptimizeResult& r,
                     const std::optional<sim::ReplayReport>& replay) {
  const GaitProblem& p = r.problem;
  md << "\n## The tendon gait\n\n"
     << Fmt("At V = %g, ", p.speed) << Fmt("D = %g ", p.step_length)
     << Fmt("with a tendon of stiffness k = %g ", p.tendon_stiffness)
     << "in series with the muscle, the cost the muscle's work (docs/tendon.md): ";
  if (r.status != SolveStatus::kConverged) {
    md << "the solve " << SolveStatusName(r.status) << ".\n";
    return;
  }
  const CostAnswer answer = AnswerCost(r);
  const GaitTrajectory& t = r.trajectory;
  md << GaitLabelName(r.features.label) << Fmt(", the muscle's C = %.6f", answer.value)
     << (answer.estimated_error ? Fmt(" ± %.1e", *answer.estimated_error)
                                : std::string(" (no estimated error)"))
     << " (" << answer.source << ")"
     << Fmt("; the spring does %.1f %% of the leg's positive work ",
            100 * (1 - t.muscle_positive_work / t.positive_work))
     << Fmt("(W+ = %.6f per step on N = ", t.positive_work) << p.intervals << ")";
  const nlohmann::json bounce = SpringMassJson(r);
  if (!bounce.is_null())
    md << Fmt("; a spring-mass gait of no muscle work exists here (L0 = %.3f)",
              bounce["rest_length"].get<double>());
  if (replay)
    md << Fmt("; MuJoCo's muscle cost %.6f", replay->cost_mujoco)
       << Fmt(" (%.1e relative), periodicity residual ", replay->work_relative_error)
       << Fmt("%.1e", replay->periodicity_residual);
  md << ". [mp4](" << name << ".mp4), ![](" << name << ".png), [gait](" << name << ".json), [replay](" << name
     << ".replay.json)\n";
}

// The map's paragraph and its figures.
void WriteMap(std::ostream& md, const RunArgs& args, const nlohmann::json& map_summary) {
  const int compared = map_summary.value("answer_cells_compared", 0);
  char costs[200] = "no walking or pendular cell of the analytic optimum's label to compare";
  if (compared > 0) {
    std::snprintf(costs, sizeof costs,
                  "the answer within 1e-4 of the analytic optimum on %d of %d walking and pendular cells "
                  "(worst %.2g), its estimated error covering the real one on %d",
                  map_summary.value("answer_cells_within_1e-4", 0), compared,
                  map_summary.value("worst_relative_answer_error", 0.0),
                  map_summary.value("answer_cells_error_covered", 0));
  }
  char buf[512];
  std::snprintf(buf, sizeof buf,
                "Map (%s × %s): %d cells, optimised labels agree with the analytic labels on %.1f%%; %s. "
                "Data: [map.csv](map/map.csv), [boundaries.csv](map/boundaries.csv), "
                "[summary.json](map/summary.json).\n\n",
                args.map_speeds.c_str(), args.map_steps.c_str(), map_summary.value("cells", 0),
                100 * map_summary.value("label_agreement", 0.0), costs);
  md << buf << "![Fig. 3: gait map](map/fig3_map.png)\n\n![Fig. 4: cost against speed](map/fig4_costs.png)\n";
}

}  // namespace

std::string RunReport(const RunArgs& args, const std::string& command_line, const SolveOptions& options,
                      const std::vector<RunGait>& gaits, const std::vector<OptimizeResult>& results,
                      const std::vector<std::optional<sim::ReplayReport>>& replays,
                      const nlohmann::json& map_summary) {
  std::ostringstream md;
  WriteIntroduction(md, args, command_line, options);
  const bool weighted = args.work_weights != std::vector<double>{1, 0};
  WriteTableHeader(md, weighted);
  for (size_t i = 0; i < results.size(); ++i) {
    const GaitProblem& p = results[i].problem;
    if (!p.free_step && p.rigid_tendon()) WriteGaitRow(md, gaits[i].name, results[i], replays[i], weighted);
  }
  for (size_t i = 0; i < results.size(); ++i) {
    if (results[i].problem.free_step) WriteChosenGait(md, gaits[i].name, results[i], replays[i]);
  }
  for (size_t i = 0; i < results.size(); ++i) {
    if (!results[i].problem.rigid_tendon()) WriteTendonGait(md, gaits[i].name, results[i], replays[i]);
  }
  md << "\n## Figures\n\n![Fig. 2: force and leg length](fig2_profiles.png)\n\n";
  if (args.map) WriteMap(md, args, map_summary);
  return md.str();
}

}  // namespace gaitopt::cli
