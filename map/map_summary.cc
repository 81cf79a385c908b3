#include "map/map_summary.h"

#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <utility>

#include "analytic/collisional.h"
#include "optimize/optimize.h"

namespace gaitopt {

namespace {

std::optional<double> Median(std::vector<double> values) {
  if (values.empty()) return std::nullopt;
  std::sort(values.begin(), values.end());
  const size_t middle = values.size() / 2;
  return values.size() % 2 ? values[middle] : 0.5 * (values[middle - 1] + values[middle]);
}

// The answer of a cell labelled as the analytic optimum against its cost: relative (to
// max(C_opt, |sin G|) on a slope), and whether the answer's error covers it.
void CompareAnswer(const SweepCell& c, const CollisionalGaits& a, double slope, MapSummary& s,
                   std::vector<double>& answer_errors) {
  const double truth = a.optimal_cost;
  const double scale = slope == 0 ? std::abs(truth) : CostErrorScale(truth, slope);
  const double error = std::abs(c.answer - truth) / scale;
  if (a.optimal == GaitLabel::kImpulsiveRunning) {
    ++s.impulsive_compared;
    s.worst_impulsive_answer = std::max(s.worst_impulsive_answer, error);
    return;
  }
  if (a.optimal != GaitLabel::kWalking && a.optimal != GaitLabel::kPendularRunning) return;
  ++s.answer_compared;
  s.answer_within_1e4 += error <= 1e-4;
  s.error_covered += c.answer_error && std::abs(c.answer - truth) <= *c.answer_error;
  if (error >= s.worst_answer) {
    s.worst_answer = error;
    s.worst_answer_speed = c.speed;
    s.worst_answer_step = c.step;
  }
  answer_errors.push_back(error);
}

}  // namespace

MapSummary SummarizeMap(const std::vector<SweepCell>& cells, const std::vector<CollisionalGaits>& analytic,
                        double cost_tolerance, double slope) {
  if (cells.size() != analytic.size())
    throw std::invalid_argument("SummarizeMap: " + std::to_string(cells.size()) + " cells but " +
                                std::to_string(analytic.size()) + " analytic gaits");
  std::map<std::pair<int, int>, GaitLabel> label_at;  // (chain, speed index) -> analytic label
  for (size_t k = 0; k < cells.size(); ++k)
    label_at[{cells[k].chain, cells[k].speed_index}] = analytic[k].optimal;

  MapSummary s;
  s.cells = static_cast<int>(cells.size());
  s.cost_tolerance = cost_tolerance;
  std::vector<double> quadratic_errors, answer_errors;
  for (size_t k = 0; k < cells.size(); ++k) {
    const SweepCell& c = cells[k];
    const CollisionalGaits& a = analytic[k];
    const bool ok = c.status == SolveStatus::kConverged;
    s.converged += ok;
    if (a.optimum_at_lower_bound || a.optimum_is_upper_bound) {
      // The label is not determined here; at the bound the cost still is, whatever the gait.
      ++s.labels_undetermined;
      if (a.optimum_at_lower_bound) {
        ++s.at_lower_bound;
        s.at_lower_bound_converged += ok;
        // The answer as `optimize` gives it (at the bound the grids' costs can coincide, and the
        // answer is then the finest C).
        s.at_lower_bound_within += ok && std::abs(c.answer - a.optimal_cost) <=
                                             cost_tolerance * CostErrorScale(a.optimal_cost, slope);
      } else {
        ++s.upper_bound_only;
      }
      continue;
    }
    if (ok && c.gait == a.optimal) {
      ++s.agree;
      CompareAnswer(c, a, slope, s, answer_errors);
      if ((a.optimal == GaitLabel::kWalking || a.optimal == GaitLabel::kPendularRunning) &&
          c.cost_extrapolated && c.cost_extrapolated_quadratic) {
        const double truth = a.optimal_cost;
        const auto relative = [&](double cost) {
          return slope == 0 ? std::abs(cost / truth - 1)
                            : std::abs(cost - truth) / CostErrorScale(truth, slope);
        };
        const double linear = relative(*c.cost_extrapolated);
        const double quadratic = relative(*c.cost_extrapolated_quadratic);
        ++s.cost_cells_compared;
        s.worst_linear = std::max(s.worst_linear, linear);
        if (quadratic >= s.worst_quadratic) {
          s.worst_quadratic = quadratic;
          s.worst_quadratic_speed = c.speed;
          s.worst_quadratic_step = c.step;
        }
        s.within += quadratic <= cost_tolerance;
        s.within_1e4 += quadratic <= 1e-4;
        auto row = std::find_if(s.by_speed.begin(), s.by_speed.end(),
                                [&](const MapSummary::SpeedRow& r) { return r.speed == c.speed; });
        if (row == s.by_speed.end()) row = s.by_speed.insert(s.by_speed.end(), {c.speed});
        ++row->cells;
        row->within += quadratic <= cost_tolerance;
        row->within_1e4 += quadratic <= 1e-4;
        row->worst_quadratic = std::max(row->worst_quadratic, quadratic);
        quadratic_errors.push_back(quadratic);
      }
      continue;
    }
    MapDisagreement d;
    d.speed = c.speed;
    d.step = c.step;
    d.direct = ok ? GaitLabelName(c.gait) : SolveStatusName(c.status);
    d.analytic = a.optimal;
    for (int dc = -1; dc <= 1; ++dc) {
      for (int di = -1; di <= 1; ++di) {
        const auto neighbour = label_at.find({c.chain + dc, c.speed_index + di});
        if (neighbour != label_at.end() && neighbour->second != a.optimal) d.next_to_boundary = true;
      }
    }
    s.disagreements_not_next_to_boundary += !d.next_to_boundary;
    s.disagreements.push_back(d);
  }
  const int determined = s.cells - s.labels_undetermined;
  s.label_agreement = determined ? static_cast<double>(s.agree) / determined : 0.0;
  std::sort(s.by_speed.begin(), s.by_speed.end(),
            [](const MapSummary::SpeedRow& a, const MapSummary::SpeedRow& b) { return a.speed < b.speed; });
  s.median_quadratic = Median(quadratic_errors);
  s.median_answer = Median(answer_errors);
  return s;
}

nlohmann::json MapSummaryJson(const MapSummary& s) {
  nlohmann::json disagreements = nlohmann::json::array();
  for (const MapDisagreement& d : s.disagreements) {
    disagreements.push_back({{"speed", d.speed},
                             {"step", d.step},
                             {"direct", d.direct},
                             {"analytic", GaitLabelName(d.analytic)},
                             {"next_to_boundary", d.next_to_boundary}});
  }
  const auto optional = [](const std::optional<double>& v) {
    return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
  };
  // A worst cell's (V, D), or null where no cell was compared.
  const auto cell = [](const std::optional<double>& speed, const std::optional<double>& step) {
    return speed ? nlohmann::json{{"speed", *speed}, {"step", *step}} : nlohmann::json(nullptr);
  };
  nlohmann::json by_speed = nlohmann::json::array();
  for (const MapSummary::SpeedRow& r : s.by_speed) {
    by_speed.push_back({{"speed", r.speed},
                        {"cells", r.cells},
                        {"within_1e-3", r.within},
                        {"within_1e-4", r.within_1e4},
                        {"worst_relative_cost_error_quadratic", r.worst_quadratic}});
  }
  return {{"cells", s.cells},
          {"converged", s.converged},
          {"label_agreement", s.label_agreement},
          {"labels_undetermined", s.labels_undetermined},
          {"cells_at_lower_bound", s.at_lower_bound},
          {"cells_at_lower_bound_converged", s.at_lower_bound_converged},
          {"cells_at_lower_bound_within_tolerance", s.at_lower_bound_within},
          {"cells_analytic_upper_bound_only", s.upper_bound_only},
          {"disagreements_not_next_to_boundary", s.disagreements_not_next_to_boundary},
          {"disagreements", disagreements},
          {"cost_cells_compared", s.cost_cells_compared},
          {"worst_relative_cost_error_linear", s.worst_linear},
          {"worst_relative_cost_error_quadratic", s.worst_quadratic},
          {"worst_cell_quadratic", cell(s.worst_quadratic_speed, s.worst_quadratic_step)},
          {"median_relative_cost_error_quadratic", optional(s.median_quadratic)},
          {"cost_cells_within_1e-3_quadratic", s.within},
          {"cost_cells_within_1e-4_quadratic", s.within_1e4},
          {"cost_by_speed", by_speed},
          {"answer_cells_compared", s.answer_compared},
          {"answer_cells_within_1e-4", s.answer_within_1e4},
          {"answer_cells_error_covered", s.error_covered},
          {"worst_relative_answer_error", s.worst_answer},
          {"worst_cell_answer", cell(s.worst_answer_speed, s.worst_answer_step)},
          {"median_relative_answer_error", optional(s.median_answer)},
          {"impulsive_cells_compared", s.impulsive_compared},
          {"worst_relative_answer_error_impulsive", s.worst_impulsive_answer}};
}

}  // namespace gaitopt
