// The summary statistics of a gait map: how the optimised cells compare with the analytic
// collisional gaits (docs/gait-map.md), as `gaitopt map` prints them and writes summary.json.
// Thread safety: pure functions of the cells.
#ifndef GAITOPT_MAP_MAP_SUMMARY_H_
#define GAITOPT_MAP_MAP_SUMMARY_H_

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "map/sweep.h"
#include "optimize/optimize.h"

namespace gaitopt {

// A cell whose optimised label is not the analytic one (or that did not converge).
struct MapDisagreement {
  double speed = 0, step = 0;
  std::string direct;  // the optimised label, or the solve status where not converged
  GaitLabel analytic = GaitLabel::kOther;
  // A grid neighbour (the 8-neighbourhood in (step, speed) index) has another analytic label.
  bool next_to_boundary = false;
};

struct MapSummary {
  int cells = 0;
  int converged = 0;
  int agree = 0;               // converged, and labelled as the analytic optimum
  double label_agreement = 0;  // agree / (cells - labels_undetermined)
  // On a slope, cells whose analytic label is left out of the label comparison: the optimum is
  // the lower bound max(0, sin G), which many gaits reach (CollisionalGaits::optimum_at_lower_bound),
  // or only an upper bound (optimum_is_upper_bound). Of the former, the converged cells whose
  // answer (AnswerCost: the quadratic C_inf where there is one) is within cost_tolerance of the
  // bound (relative to max(C_opt, |sin G|)).
  int labels_undetermined = 0;
  int at_lower_bound = 0, at_lower_bound_converged = 0, at_lower_bound_within = 0;
  int upper_bound_only = 0;
  std::vector<MapDisagreement> disagreements;
  int disagreements_not_next_to_boundary = 0;
  // The cost comparison, on the agreeing walking and pendular-running cells with both fits: the
  // relative error |C_inf / C_opt - 1| against CollisionalGaits::optimal_cost. (Impulsive running
  // is left out: its stance at epsilon, not the grid, sets its excess; docs/collisional.md.)
  int cost_cells_compared = 0;
  double worst_linear = 0;                                            // of the linear fit
  double worst_quadratic = 0;                                         // of the quadratic fit
  std::optional<double> worst_quadratic_speed, worst_quadratic_step;  // the cell of worst_quadratic
  std::optional<double> median_quadratic;
  int within = 0;  // compared cells whose quadratic error is at most cost_tolerance
  double cost_tolerance = 1e-3;
  int within_1e4 = 0;  // compared cells whose quadratic error is at most 1e-4
  // The answer (SweepCell::answer) on the same cells, and whether its estimated error covers its
  // real one, |answer - C_opt| <= answer_error (error_covered; a cell with no error is not).
  int answer_compared = 0, answer_within_1e4 = 0, error_covered = 0;
  double worst_answer = 0;
  std::optional<double> worst_answer_speed, worst_answer_step, median_answer;
  // The answer on the agreeing impulsive-running cells: its relative error, the stance bound's
  // excess (docs/collisional.md), at worst.
  int impulsive_compared = 0;
  double worst_impulsive_answer = 0;
  // The comparison row by row in V, slowest first: where the slow corner's error lies.
  struct SpeedRow {
    double speed = 0;
    int cells = 0;  // compared cells at this V
    int within = 0, within_1e4 = 0;
    double worst_quadratic = 0;
  };
  std::vector<SpeedRow> by_speed;
};

// Summarises `cells` (any order, each with its chain and speed_index in the sweep's grid) against
// `analytic`, the collisional gaits at the same cells (analytic[k] at cells[k]). Throws
// std::invalid_argument if the sizes differ.
// On a slope the relative errors are against max(C_opt, |sin G|), the scale of the lift (a passive
// walk has C_opt = 0); `slope` 0 keeps |C_inf / C_opt - 1|.
MapSummary SummarizeMap(const std::vector<SweepCell>& cells, const std::vector<CollisionalGaits>& analytic,
                        double cost_tolerance = 1e-3, double slope = 0);

// The keys of summary.json (docs/gait-map.md), without provenance.
nlohmann::json MapSummaryJson(const MapSummary& summary);

}  // namespace gaitopt

#endif  // GAITOPT_MAP_MAP_SUMMARY_H_
