// What `gaitopt map` writes and prints: map.csv, boundaries.csv, Fig. 4's data, summary.json and
// the lines about them.
#include <cmath>
#include <cstdio>
#include <sstream>

#include "app/internal.h"
#include "app/provenance.h"
#include "map/map_summary.h"

namespace gaitopt::cli {

std::string MapCsv(const std::vector<SweepCell>& cells, const std::vector<CollisionalGaits>& analytic,
                   const GaitProblem& base) {
  std::ostringstream csv;
  csv << "speed,step,gait,cost,cost_extrapolated,cost_extrapolated_quadratic,walking_cost,walking_feasible,"
         "impulsive_running_cost,pendular_running_cost,pendular_running_angle,flat_walking_cost,analytic_"
         "cost,"
         "analytic_label,status,max_violation,iterations,seconds,observed_order,knots,analytic_at_lower_"
         "bound,"
         "analytic_upper_bound_only,answer,answer_error,cost_swing\n";
  for (size_t k = 0; k < cells.size(); ++k) {
    const SweepCell& c = cells[k];
    const CollisionalGaits& a = analytic[k];
    const bool ok = c.status == SolveStatus::kConverged;
    csv << Num(c.speed) << "," << Num(c.step) << "," << (ok ? GaitLabelName(c.gait) : "") << ","
        << (ok ? Num(c.cost) : "") << "," << Num(ok ? c.cost_extrapolated : std::nullopt) << ","
        << Num(ok ? c.cost_extrapolated_quadratic : std::nullopt) << "," << Num(a.walking.cost) << ","
        << (a.walking.feasible ? "true" : "false") << "," << Num(a.impulsive_running) << ","
        << Num(a.pendular_running.cost) << "," << Num(a.pendular_running.angle) << ","
        << Num(a.flat_walking.cost) << "," << Num(a.optimal_cost) << "," << GaitLabelName(a.optimal) << ","
        << SolveStatusName(c.status) << "," << Num(c.max_violation) << "," << c.iterations << ","
        << Num(c.seconds) << "," << Num(ok ? c.observed_order : std::nullopt) << ",";
    for (size_t g = 0; g < c.knots.size(); ++g) csv << (g ? " " : "") << c.knots[g];
    csv << "," << (a.optimum_at_lower_bound ? "true" : "false") << ","
        << (a.optimum_is_upper_bound ? "true" : "false") << "," << (ok ? Num(c.answer) : "") << ","
        << Num(ok ? c.answer_error : std::nullopt) << ","
        << Num(SwingCostPerDistance(c.speed, c.step, base.swing_cost, base.swing_exponent)) << "\n";
  }
  return csv.str();
}

std::string Fig4CurvesCsv(const std::vector<std::string>& curve_rows) {
  std::ostringstream curves;
  curves << "step,speed,walking,walking_feasible,impulsive_running,pendular_running,flat_walking\n";
  for (const std::string& row : curve_rows) curves << row;
  return curves.str();
}

std::string Fig4PointsCsv(const std::vector<SweepCell>& curve_cells) {
  std::ostringstream points;
  points << "step,speed,gait,cost,cost_extrapolated,cost_extrapolated_quadratic,status,answer,answer_error\n";
  for (const SweepCell& c : curve_cells) {
    const bool ok = c.status == SolveStatus::kConverged;
    points << Num(c.step) << "," << Num(c.speed) << "," << (ok ? GaitLabelName(c.gait) : "") << ","
           << (ok ? Num(c.cost) : "") << "," << Num(ok ? c.cost_extrapolated : std::nullopt) << ","
           << Num(ok ? c.cost_extrapolated_quadratic : std::nullopt) << "," << SolveStatusName(c.status)
           << "," << (ok ? Num(c.answer) : "") << "," << Num(ok ? c.answer_error : std::nullopt) << "\n";
  }
  return points.str();
}

nlohmann::json MapSummaryFile(const MapSummary& stats, const MapSweeps& sweeps,
                              const std::vector<SweepCell>& cells, const std::vector<SweepCell>& curve_cells,
                              const nlohmann::json& loads, const MapArgs& args,
                              const std::string& command_line) {
  const std::vector<double>& speeds = sweeps.speeds;
  const std::vector<double>& steps = sweeps.steps;
  const std::vector<double>& curve_steps = sweeps.curve_steps;
  nlohmann::json summary = MapSummaryJson(stats);
  // Cells whose solver threw (SolveCell): failed, with the reason, and the sweep went on.
  nlohmann::json cell_errors = nlohmann::json::array();
  for (const std::vector<SweepCell>* list : {&cells, &curve_cells})
    for (const SweepCell& c : *list)
      if (!c.error.empty())
        cell_errors.push_back({{"sweep", list == &cells ? "map" : "fig4"},
                               {"speed", c.speed},
                               {"step", c.step},
                               {"error", c.error}});
  summary["cell_errors"] = cell_errors;
  // Under MPI each rank's, on worker processes each process's share of the cells solved in this
  // run, and their solves' core-seconds (null where neither ran).
  summary["ranks"] = loads["ranks"];
  summary["worker_processes"] = loads["worker_processes"];
  summary["provenance"] = MakeProvenance(
      command_line,
      {{"speeds", speeds},
       {"steps", steps},
       {"curve_steps", curve_steps},
       {"knots", args.knots},
       {"refine", args.refine},
       {"max_knots", args.max_knots},
       {"starts", args.starts},
       {"seed", args.seed},
       {"smoothing", args.smoothing},
       {"smoothing_speed", args.smoothing_speed},
       {"end_refinement", args.end_refinement},
       {"slope", args.slope},
       {"swing_cost", args.swing_cost},
       // null for the rigid leg (JSON has no inf)
       {"tendon_stiffness",
        std::isinf(args.tendon_stiffness) ? nlohmann::json(nullptr) : nlohmann::json(args.tendon_stiffness)},
       {"piece_length", args.piece_length},
       {"solver", args.solver}});
  return summary;
}

void PrintMapSummary(const MapSummary& stats, const nlohmann::json& cell_errors, const std::string& out_dir) {
  std::printf(
      "map: %d cells, %d converged; labels agree with the analytic map on %.1f%% (%d disagreement%s, %d "
      "not next to a boundary)\n",
      stats.cells, stats.converged, 100.0 * stats.label_agreement,
      static_cast<int>(stats.disagreements.size()), stats.disagreements.size() == 1 ? "" : "s",
      stats.disagreements_not_next_to_boundary);
  if (stats.labels_undetermined > 0) {
    std::printf(
        "     %d cells without a determined label: %d where the optimum is the lower bound max(0, sin G) "
        "(C_inf within %.0e of it on %d of %d converged), %d where the analytic optimum is "
        "only an upper bound\n",
        stats.labels_undetermined, stats.at_lower_bound, stats.cost_tolerance, stats.at_lower_bound_within,
        stats.at_lower_bound_converged, stats.upper_bound_only);
  }
  if (stats.cost_cells_compared == 0) {
    std::printf("     extrapolated costs not compared: that needs three grids in --knots\n");
  } else {
    std::printf(
        "     quadratic C_inf within %.0e of the analytic optimum on %d of %d walking/pendular cells "
        "(1e-4: %d; median %.1e); worst %.2g (linear), %.2g (quadratic, at V = %.3g, D = %.3g)\n",
        stats.cost_tolerance, stats.within, stats.cost_cells_compared, stats.within_1e4,
        *stats.median_quadratic, stats.worst_linear, stats.worst_quadratic, *stats.worst_quadratic_speed,
        *stats.worst_quadratic_step);
  }
  if (stats.answer_compared > 0) {
    std::printf(
        "     the answer within 1e-4 of the analytic optimum on %d of %d walking/pendular cells (median "
        "%.1e; worst %.2g, at V = %.3g, D = %.3g); its estimated error covers the real one on %d of %d\n",
        stats.answer_within_1e4, stats.answer_compared, *stats.median_answer, stats.worst_answer,
        *stats.worst_answer_speed, *stats.worst_answer_step, stats.error_covered, stats.answer_compared);
  }
  if (stats.impulsive_compared > 0) {
    std::printf(
        "     impulsive running: the answer within %.2g of the analytic cost on %d cells (the "
        "stance bound's excess)\n",
        stats.worst_impulsive_answer, stats.impulsive_compared);
  }
  if (!cell_errors.empty()) {
    std::printf("     %zu cells failed because the solver threw, the first at V = %.3g, D = %.3g: %s\n",
                cell_errors.size(), cell_errors[0]["speed"].get<double>(),
                cell_errors[0]["step"].get<double>(), cell_errors[0]["error"].get<std::string>().c_str());
  }
  std::printf("     wrote %s/{map.csv, boundaries.csv, fig4_curves.csv, fig4_points.csv, summary.json}\n",
              out_dir.c_str());
}

}  // namespace gaitopt::cli
