// What `gaitopt choose` summarises: where the chosen gait changes with speed, optimised and
// analytic, and the power law D* ~ V^beta of the chosen walk (docs/swing-cost.md, "The chosen gait").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "app/choose.h"
#include "app/provenance.h"

namespace gaitopt::cli {
namespace {

// The analytic transitions are bracketed by the speeds' own analytic choices, then bisected this
// many times (a bracket of 0.05 to 5e-5; each evaluation is a search over D of ~0.4 s).
constexpr int kBisections = 10;

std::optional<GaitLabel> AnalyticGait(const GaitProblem& base, double speed) {
  GaitProblem p = base;
  p.speed = speed;
  const std::optional<FreeStepGaits> a = FreeStepLimit(p);
  if (!a) return std::nullopt;
  return a->optimum.gait;
}

// Speeds where the analytic chosen gait changes between neighbouring speeds of `rows`: each change
// bisected from the gait before it, and the search continued past it where the gait it changed to
// is not yet the later speed's (two changes between two speeds).
nlohmann::json AnalyticTransitions(const std::vector<ChooseRow>& rows, const GaitProblem& base) {
  nlohmann::json out = nlohmann::json::array();
  for (size_t i = 1; i < rows.size(); ++i) {
    const auto& a = rows[i - 1].analytic;
    const auto& b = rows[i].analytic;
    if (!a || !b) continue;
    double from_speed = rows[i - 1].speed;
    GaitLabel from = a->optimum.gait;
    for (int change = 0; change < 3 && from != b->optimum.gait; ++change) {
      double left = from_speed, right = rows[i].speed;
      std::optional<GaitLabel> to = b->optimum.gait;
      for (int k = 0; k < kBisections; ++k) {
        const double mid = 0.5 * (left + right);
        const std::optional<GaitLabel> gm = AnalyticGait(base, mid);
        if (gm && *gm == from) {
          left = mid;
        } else {
          right = mid;
          to = gm;
        }
      }
      if (!to) break;
      out.push_back({{"from", GaitLabelName(from)},
                     {"to", GaitLabelName(*to)},
                     {"speed", 0.5 * (left + right)},
                     {"bracket", std::abs(right - left)}});
      from = *to;
      from_speed = right;
    }
  }
  return out;
}

// Between neighbouring converged speeds whose optimum's label differs.
nlohmann::json OptimisedTransitions(const std::vector<ChooseRow>& rows, const nlohmann::json& analytic) {
  nlohmann::json out = nlohmann::json::array();
  const ChooseRow* last = nullptr;
  for (const ChooseRow& row : rows) {
    if (row.result.status != SolveStatus::kConverged) continue;
    if (last && last->result.features.label != row.result.features.label) {
      const std::string from = GaitLabelName(last->result.features.label);
      const std::string to = GaitLabelName(row.result.features.label);
      nlohmann::json t = {{"from", from},
                          {"to", to},
                          {"speed_below", last->speed},
                          {"speed_above", row.speed},
                          {"speed", 0.5 * (last->speed + row.speed)},
                          {"analytic_speed", nullptr},
                          {"analytic_within", false}};
      for (const nlohmann::json& a : analytic) {
        if (a["from"] != from || a["to"] != to) continue;
        const double s = a["speed"];
        t["analytic_speed"] = s;
        t["analytic_within"] = std::min(last->speed, row.speed) <= s && s <= std::max(last->speed, row.speed);
      }
      out.push_back(t);
    }
    last = &row;
  }
  return out;
}

// Least squares of log D = log a + beta log V over the (V, D) given; null for fewer than two.
nlohmann::json PowerLaw(const std::vector<std::pair<double, double>>& points) {
  if (points.size() < 2) return nullptr;
  double sx = 0, sy = 0, sxx = 0, sxy = 0;
  for (const auto& [v, d] : points) {
    sx += std::log(v);
    sy += std::log(d);
    sxx += std::log(v) * std::log(v);
    sxy += std::log(v) * std::log(d);
  }
  const double n = static_cast<double>(points.size());
  const double beta = (n * sxy - sx * sy) / (n * sxx - sx * sx);
  return {{"exponent", beta}, {"coefficient", std::exp((sy - beta * sx) / n)}, {"points", points.size()}};
}

// The fits over the converged speeds whose optimum walks with D inside its bounds.
nlohmann::json WalkingExponent(const std::vector<ChooseRow>& rows) {
  std::vector<std::pair<double, double>> optimised, analytic;
  for (const ChooseRow& row : rows) {
    const OptimizeResult& r = row.result;
    if (r.status != SolveStatus::kConverged || r.features.label != GaitLabel::kWalking) continue;
    if (StepOnLowerBound(r.problem) || StepOnUpperBound(r.problem)) continue;
    optimised.emplace_back(row.speed, r.problem.step_length);
    if (row.analytic && row.analytic->walking)
      analytic.emplace_back(row.speed, row.analytic->walking->step_length);
  }
  nlohmann::json j = {
      {"optimised", PowerLaw(optimised)}, {"analytic", PowerLaw(analytic)}, {"human", kHumanStepExponent}};
  if (!optimised.empty()) j["speeds"] = {optimised.front().first, optimised.back().first};
  return j;
}

}  // namespace

nlohmann::json ChooseSummary(const std::vector<ChooseRow>& rows, const GaitProblem& base,
                             const ChooseArgs& args, const std::string& solver,
                             const std::string& command_line) {
  int converged = 0;
  for (const ChooseRow& row : rows) converged += row.result.status == SolveStatus::kConverged;
  const nlohmann::json analytic = AnalyticTransitions(rows, base);
  return {{"schema", "gaitopt.choose/1"},
          {"swing_cost", {base.swing_cost, base.swing_exponent}},
          {"slope", base.slope},
          {"work_weights", {base.positive_work_weight, base.negative_work_weight}},
          {"free_step", {base.step_min, base.step_max}},
          {"speeds", rows.size()},
          {"converged", converged},
          {"transitions", {{"optimised", OptimisedTransitions(rows, analytic)}, {"analytic", analytic}}},
          {"human_transition_speed", kHumanTransitionSpeed},
          {"walking_exponent", WalkingExponent(rows)},
          {"provenance", MakeProvenance(command_line, {{"speeds", args.speeds},
                                                       {"swing_cost", args.swing_cost},
                                                       {"free_step", args.free_step_range},
                                                       {"slope", args.slope},
                                                       {"work_weights", args.work_weights},
                                                       {"knots", args.knots},
                                                       {"refine", args.refine},
                                                       {"max_knots", args.max_knots},
                                                       {"starts", args.starts},
                                                       {"seed", args.seed},
                                                       {"end_refinement", args.end_refinement},
                                                       {"solver", solver}})}};
}

void PrintChoose(const nlohmann::json& s, const std::string& out_dir) {
  std::printf("choose: %d of %d speeds converged; swing cost c = %g, k = %g\n", s["converged"].get<int>(),
              s["speeds"].get<int>(), s["swing_cost"][0].get<double>(), s["swing_cost"][1].get<double>());
  for (const nlohmann::json& t : s["transitions"]["optimised"]) {
    char analytic[64] = "none";
    if (!t["analytic_speed"].is_null())
      std::snprintf(analytic, sizeof analytic, "%.4f", t["analytic_speed"].get<double>());
    std::printf("  %s -> %s between V = %g and %g (analytic %s)\n", t["from"].get<std::string>().c_str(),
                t["to"].get<std::string>().c_str(), t["speed_below"].get<double>(),
                t["speed_above"].get<double>(), analytic);
  }
  std::string analytic = "  analytic changes:";
  for (const nlohmann::json& t : s["transitions"]["analytic"]) {
    char change[160];
    std::snprintf(change, sizeof change, " %s -> %s at V = %.4f;", t["from"].get<std::string>().c_str(),
                  t["to"].get<std::string>().c_str(), t["speed"].get<double>());
    analytic += change;
  }
  if (!s["transitions"]["analytic"].empty())
    std::printf("%s\n", analytic.substr(0, analytic.size() - 1).c_str());
  const nlohmann::json& w = s["walking_exponent"];
  if (!w["optimised"].is_null()) {
    char analytic[32] = "none";
    if (!w["analytic"].is_null())
      std::snprintf(analytic, sizeof analytic, "%.3f", w["analytic"]["exponent"].get<double>());
    std::printf("  walking step D* ~ V^%.3f over V = %g..%g (analytic %s; humans %.2f)\n",
                w["optimised"]["exponent"].get<double>(), w["speeds"][0].get<double>(),
                w["speeds"][1].get<double>(), analytic, w["human"].get<double>());
  }
  std::printf("  wrote %s/{choose.csv, choose_analytic.csv, choose.json, gaits/}\n", out_dir.c_str());
}

}  // namespace gaitopt::cli
