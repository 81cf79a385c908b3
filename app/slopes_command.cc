// gaitopt slopes: the least-work gait and its costs against the ground's slope at fixed (V, D),
// beside the slope's analytic gaits, the lower bound of S2b/S2d and the walk's passive slope
// (docs/collisional.md, S2, S17, S21-S22).
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <mutex>
#include <sstream>

#include "analytic/collisional.h"
#include "app/commands.h"
#include "app/internal.h"
#include "app/progress.h"
#include "app/provenance.h"
#include "app/ranges.h"
#include "app/solver.h"
#include "app/subprocess.h"
#include "build_info.h"
#include "io/gait_file.h"
#include "optimize/optimize.h"
#include "util/parallel.h"

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// Human-like points in the model's units (l_max ~ 0.9 m, sqrt(g l_max) ~ 3 m/s): a walk at
// 1.35 m/s with 0.6 m steps, where the optimum is the inverted-pendulum walk, and a run at
// 3.3 m/s with 1.1 m steps, where it is the impulsive run.
constexpr double kWalkingPoint[2] = {0.45, 0.65};
constexpr double kRunningPoint[2] = {1.1, 1.2};
// Samples of the analytic curves over the slope range.
constexpr int kAnalyticSamples = 241;

nlohmann::json Json(const std::optional<double>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}

// S2b and S2d: the least C and C_w any periodic gait on slope G can have.
double LowerBound(double slope) {
  return std::max(0.0, std::sin(slope));
}
double WeightedLowerBound(double slope, double b1, double b2) {
  return b1 * std::max(0.0, std::sin(slope)) + b2 * std::max(0.0, -std::sin(slope));
}
// S2c: C_w of any periodic gait of cost C on slope G.
double Weighted(double cost, double slope, double b1, double b2) {
  return (b1 + b2) * cost - b2 * std::sin(slope);
}

// One row of slopes.csv: the optimum at (V, D, G) and the analytic gaits there.
struct SlopeRow {
  int point = 0;
  double speed = 0, step = 0, slope = 0;
  OptimizeResult result;
  SlopeCollisionalGaits analytic;
  std::string gait_file;  // relative to the output directory; empty if none was written
};

std::string GaitFileName(const SlopeRow& row) {
  char name[96];
  std::snprintf(name, sizeof name, "gaits/V%.4g_D%.4g_G%+.4f.json", row.speed, row.step, row.slope);
  return name;
}

std::string AnalyticCsv(const std::vector<std::pair<double, double>>& points, double lo, double hi, double b1,
                        double b2) {
  std::ostringstream csv;
  csv << "speed,step,slope,grade,walking_cost,walking_feasible,impulsive_running_cost,pendular_running_cost,"
         "analytic_cost,analytic_label,lower_bound,walking_cost_weighted,impulsive_running_cost_weighted,"
         "pendular_running_cost_weighted,analytic_cost_weighted,lower_bound_weighted\n";
  for (const auto& [v, d] : points) {
    for (int i = 0; i < kAnalyticSamples; ++i) {
      const double g = lo == hi ? lo : lo + (hi - lo) * i / (kAnalyticSamples - 1);
      const SlopeCollisionalGaits a = CollisionalOnSlope(v, d, g);
      // Empty fields where the walk (no arc that slow) or the pendular run (no feasible member)
      // does not exist.
      std::string walk, walk_weighted, pendular, pendular_weighted;
      if (a.walking) {
        walk = Precise(a.walking->cost);
        walk_weighted = Precise(Weighted(a.walking->cost, g, b1, b2));
      }
      if (a.pendular_running) {
        pendular = Precise(a.pendular_running->cost);
        pendular_weighted = Precise(Weighted(a.pendular_running->cost, g, b1, b2));
      }
      csv << Precise(v) << "," << Precise(d) << "," << Precise(g) << "," << Precise(std::tan(g)) << ","
          << walk << "," << (a.walking && a.walking->feasible ? "true" : "false") << ","
          << Precise(a.impulsive_running.cost) << "," << pendular << "," << Precise(a.optimal_cost) << ","
          << GaitLabelName(a.optimal) << "," << Precise(LowerBound(g)) << "," << walk_weighted << ","
          << Precise(Weighted(a.impulsive_running.cost, g, b1, b2)) << "," << pendular_weighted << ","
          << Precise(Weighted(a.optimal_cost, g, b1, b2)) << "," << Precise(WeightedLowerBound(g, b1, b2))
          << "\n";
      if (lo == hi) break;
    }
  }
  return csv.str();
}

// What `slopes` does, once its arguments are checked.
struct SlopesPlan {
  std::vector<std::pair<double, double>> points;  // (V, D)
  std::vector<double> slopes;
  std::vector<GaitProblem> problems;  // at each point, each slope: the rows' order
  int jobs = 1;
  SolveOptions options;
};

// Every check of `slopes`, before the first solve; the output directory made.
SlopesPlan PlanSlopes(const SlopesArgs& args) {
  SlopesPlan plan;
  std::vector<std::pair<double, double>>& points = plan.points;
  if (args.speed.has_value() != args.step.has_value())
    throw UsageError("--speed and --step go together (neither: a walking and a running point)");
  if (args.speed) {
    points.emplace_back(*args.speed, *args.step);
  } else {
    points.emplace_back(kWalkingPoint[0], kWalkingPoint[1]);
    points.emplace_back(kRunningPoint[0], kRunningPoint[1]);
  }
  plan.slopes = ParseValues("--slopes", args.slopes);
  const std::vector<double>& slopes = plan.slopes;
  for (double g : slopes) {
    if (!(std::abs(g) < 0.5)) throw UsageError("--slopes: G = " + Precise(g) + " must satisfy |G| < 0.5 rad");
  }
  std::vector<ProblemPoint> problem_points;
  for (const auto& [v, d] : points) {
    for (double g : slopes) problem_points.push_back({v, d, g});
  }
  const ProblemArgs shared = ProblemArgsOf(args, std::move(problem_points));
  ProblemSetup setup = BuildProblems(shared);  // UsageError on a bad V, D, slope or weights
  plan.problems = std::move(setup.problems);
  plan.jobs = Jobs(args.jobs);
  plan.options = std::move(setup.options);
  plan.options.jobs = 1;  // the slopes run side by side instead
  CheckOutputDir((fs::path(args.out_dir) / "gaits").string(),
                 (fs::path(args.out_dir) / "slopes.csv").string());
  return plan;
}

// Each (point, slope) solved on its own (multi-start, no warm start from a neighbour), so that the
// rows do not depend on --jobs or on the slope list around them.
std::vector<SlopeRow> SolveRows(const SlopesPlan& plan) {
  const std::vector<std::pair<double, double>>& points = plan.points;
  const std::vector<double>& slopes = plan.slopes;
  const SolveOptions& options = plan.options;
  std::vector<SlopeRow> rows;
  for (size_t p = 0; p < points.size(); ++p) {
    for (double g : slopes) {
      SlopeRow row;
      row.point = static_cast<int>(p);
      row.speed = points[p].first;
      row.step = points[p].second;
      row.slope = g;
      rows.push_back(row);
    }
  }
  ProgressPrinter progress("slopes", "gaits");
  SweepProgress state;
  state.total = static_cast<int>(rows.size());
  std::mutex mutex;
  const auto t0 = std::chrono::steady_clock::now();
  ParallelFor(static_cast<int>(rows.size()), plan.jobs, [&](int i) {
    SlopeRow& row = rows[i];
    row.result = Optimize(plan.problems[i], options);
    row.analytic = CollisionalOnSlope(row.speed, row.step, row.slope);
    const std::lock_guard<std::mutex> lock(mutex);
    ++state.done;
    if (row.result.status != SolveStatus::kConverged) ++state.failed;
    state.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress(state);
  });
  return rows;
}

// The gait file of each converged row (its name set in the row), and slopes.csv.
std::string WriteGaitsAndTable(std::vector<SlopeRow>& rows, const SlopesArgs& args,
                               const std::string& command_line, int& converged) {
  const double b1 = args.work_weights[0], b2 = args.work_weights[1];
  const auto path = [&](const std::string& name) { return (fs::path(args.out_dir) / name).string(); };
  std::ostringstream csv;
  csv << "speed,step,slope,grade,gait,status,cost,cost_extrapolated,cost_extrapolated_quadratic,cost_"
         "negative,"
         "cost_weighted,cost_weighted_extrapolated,cost_weighted_extrapolated_quadratic,answer,answer_"
         "weighted,"
         "net_work_per_distance,lower_bound,lower_bound_weighted,analytic_walking_cost,analytic_walking_"
         "feasible,"
         "analytic_impulsive_running_cost,analytic_pendular_running_cost,analytic_cost,analytic_label,"
         "analytic_cost_weighted,relative_error,max_violation,knots,seconds,gait_file\n";
  converged = 0;
  for (SlopeRow& row : rows) {
    const OptimizeResult& r = row.result;
    const SlopeCollisionalGaits& a = row.analytic;
    const bool ok = r.status == SolveStatus::kConverged;
    converged += ok;
    std::optional<double> answer, answer_weighted, relative_error;
    if (ok) {
      row.gait_file = GaitFileName(row);
      const nlohmann::json provenance = MakeProvenance(command_line, OptionsJson(r.problem, r.options));
      WriteOutput(path(row.gait_file), GaitJson(r, provenance, OptimizeWarnings(r)).dump(1) + "\n");
      answer = AnswerCost(r).value;
      answer_weighted = AnswerCostWeighted(r).value;
      relative_error = (*answer - a.optimal_cost) / CostErrorScale(a.optimal_cost, row.slope);
    }
    const auto when_ok = [&](double v) { return ok ? Precise(v) : std::string(); };
    csv << Precise(row.speed) << "," << Precise(row.step) << "," << Precise(row.slope) << ","
        << Precise(std::tan(row.slope)) << "," << (ok ? GaitLabelName(r.features.label) : "") << ","
        << SolveStatusName(r.status) << "," << when_ok(r.trajectory.cost) << ","
        << Precise(ok ? r.cost_extrapolated : std::nullopt) << ","
        << Precise(ok ? r.cost_extrapolated_quadratic : std::nullopt) << ","
        << when_ok(r.trajectory.cost_negative) << "," << when_ok(r.trajectory.cost_weighted) << ","
        << Precise(ok ? r.cost_weighted_extrapolated : std::nullopt) << ","
        << Precise(ok ? r.cost_weighted_extrapolated_quadratic : std::nullopt) << "," << Precise(answer)
        << "," << Precise(answer_weighted) << ","
        << when_ok((r.trajectory.positive_work + r.trajectory.negative_work) / row.step) << ","
        << Precise(LowerBound(row.slope)) << "," << Precise(WeightedLowerBound(row.slope, b1, b2)) << ","
        << Precise(a.walking ? std::optional(a.walking->cost) : std::nullopt) << ","
        << (a.walking && a.walking->feasible ? "true" : "false") << "," << Precise(a.impulsive_running.cost)
        << "," << Precise(a.pendular_running ? std::optional(a.pendular_running->cost) : std::nullopt) << ","
        << Precise(a.optimal_cost) << "," << GaitLabelName(a.optimal) << ","
        << Precise(Weighted(a.optimal_cost, row.slope, b1, b2)) << "," << Precise(relative_error) << ","
        << Precise(r.max_violation) << ",";
    for (size_t g = 0; g < r.options.intervals.size(); ++g) csv << (g ? " " : "") << r.options.intervals[g];
    csv << "," << Precise(r.seconds) << "," << row.gait_file << "\n";
  }
  return csv.str();
}

// Point `p`'s summary: the walk's passive slope (S17), the analytic least weighted cost (S21)
// over [lo, hi] and the optimiser's least weighted cost among the slopes solved.
nlohmann::json PointSummary(const std::vector<SlopeRow>& rows, size_t p, double v, double d, double b1,
                            double b2, double lo, double hi) {
  const std::optional<double> passive = PassiveSlope(v, d);
  const WeightedSlopeMinimum least = LeastWeightedCostOverSlopes(v, d, b1, b2, lo, hi);
  nlohmann::json optimised = nullptr;
  double worst = 0, worst_net_work = 0;
  int point_converged = 0, point_rows = 0;
  for (const SlopeRow& row : rows) {
    if (row.point != static_cast<int>(p)) continue;
    ++point_rows;
    if (row.result.status != SolveStatus::kConverged) continue;
    ++point_converged;
    const OptimizeResult& r = row.result;
    const double cw = AnswerCostWeighted(r).value;
    if (optimised.is_null() || cw < optimised["cost_weighted"].get<double>()) {
      optimised = {{"slope", row.slope},
                   {"grade", std::tan(row.slope)},
                   {"cost_weighted", cw},
                   {"gait", GaitLabelName(r.features.label)}};
    }
    worst = std::max(worst, std::abs((AnswerCost(r).value - row.analytic.optimal_cost) /
                                     CostErrorScale(row.analytic.optimal_cost, row.slope)));
    // S2a at the finest grid: W+ + W- = D sin G.
    worst_net_work = std::max(worst_net_work, std::abs(r.trajectory.positive_work +
                                                       r.trajectory.negative_work - d * std::sin(row.slope)));
  }
  return nlohmann::json(
      {{"speed", v},
       {"step", d},
       {"converged", point_converged},
       {"slopes", point_rows},
       {"passive_slope", Json(passive)},
       {"passive_slope_grade", passive ? nlohmann::json(std::tan(*passive)) : nlohmann::json(nullptr)},
       {"passive_walking_exists", passive ? PassiveWalking(d, *passive).exists : false},
       {"level_optimal_gait", GaitLabelName(Collisional(v, d).optimal)},
       {"analytic_least_weighted",
        {{"slope", least.slope},
         {"at_range_end", least.slope <= lo || least.slope >= hi},
         {"grade", std::tan(least.slope)},
         {"cost_weighted", least.cost_weighted},
         {"cost", least.cost},
         {"gait", GaitLabelName(least.gait)}}},
       {"optimised_least_weighted", optimised},
       {"worst_relative_error", point_converged ? nlohmann::json(worst) : nlohmann::json(nullptr)},
       {"worst_net_work_error", point_converged ? nlohmann::json(worst_net_work) : nlohmann::json(nullptr)}});
}

// What `slopes` prints of each point's summary.
void PrintSlopes(const nlohmann::json& point_summaries) {
  for (const nlohmann::json& s : point_summaries) {
    const nlohmann::json& least = s["analytic_least_weighted"];
    std::printf("  V = %g, D = %g: least analytic C_w %.4f at G = %+.4f (%+.1f %% grade, %s%s)",
                s["speed"].get<double>(), s["step"].get<double>(), least["cost_weighted"].get<double>(),
                least["slope"].get<double>(), 100 * least["grade"].get<double>(),
                least["gait"].get<std::string>().c_str(),
                least["at_range_end"].get<bool>() ? "; at the end of --slopes" : "");
    if (!s["optimised_least_weighted"].is_null()) {
      std::printf("; optimised %.4f at G = %+.4f",
                  s["optimised_least_weighted"]["cost_weighted"].get<double>(),
                  s["optimised_least_weighted"]["slope"].get<double>());
    }
    std::printf("\n");
    if (!s["passive_slope"].is_null()) {
      std::printf("    the walk's passive slope G_p = %+.4f (%+.1f %% grade)\n",
                  s["passive_slope"].get<double>(), 100 * s["passive_slope_grade"].get<double>());
    }
    if (!s["worst_relative_error"].is_null()) {
      std::printf(
          "    C_inf against the analytic optimum: worst %.1e (of max(C, |sin G|)); net work against D sin "
          "G: "
          "worst %.1e\n",
          s["worst_relative_error"].get<double>(), s["worst_net_work_error"].get<double>());
    }
  }
}

}  // namespace

int RunSlopes(const SlopesArgs& args, const std::string& command_line) {
  // Everything is checked before the first solve.
  const SlopesPlan plan = PlanSlopes(args);
  const std::vector<std::pair<double, double>>& points = plan.points;
  const std::vector<double>& slopes = plan.slopes;
  const double b1 = args.work_weights[0], b2 = args.work_weights[1];
  const auto path = [&](const std::string& name) { return (fs::path(args.out_dir) / name).string(); };
  std::vector<SlopeRow> rows = SolveRows(plan);
  // The gait files, then the table.
  int converged = 0;
  const std::string csv = WriteGaitsAndTable(rows, args, command_line, converged);
  const double lo = *std::min_element(slopes.begin(), slopes.end());
  const double hi = *std::max_element(slopes.begin(), slopes.end());
  nlohmann::json point_summaries = nlohmann::json::array();
  for (size_t p = 0; p < points.size(); ++p)
    point_summaries.push_back(PointSummary(rows, p, points[p].first, points[p].second, b1, b2, lo, hi));
  nlohmann::json summary = {
      {"schema", "gaitopt.slopes/1"},
      {"work_weights", {b1, b2}},
      {"slopes", slopes},
      {"gaits", rows.size()},
      {"converged", converged},
      {"points", point_summaries},
      {"provenance", MakeProvenance(command_line, {{"points", points},
                                                   {"slopes", slopes},
                                                   {"work_weights", args.work_weights},
                                                   {"knots", args.knots},
                                                   {"refine", args.refine},
                                                   {"max_knots", args.max_knots},
                                                   {"starts", args.starts},
                                                   {"seed", args.seed},
                                                   {"end_refinement", args.end_refinement},
                                                   {"solver", SolverName(plan.options)}})}};
  WriteOutput(path("slopes.csv"), csv);
  WriteOutput(path("slopes_analytic.csv"), AnalyticCsv(points, lo, hi, b1, b2));
  WriteOutput(path("slopes.json"), summary.dump(1) + "\n");

  std::printf("slopes: %d of %zu gaits converged; weights B1 = %g, B2 = %g\n", converged, rows.size(), b1,
              b2);
  PrintSlopes(point_summaries);
  std::printf("  wrote %s/{slopes.csv, slopes_analytic.csv, slopes.json, gaits/}\n", args.out_dir.c_str());
  if (args.figures) DrawFigure("fig5_slope.py", args.out_dir, "fig5_slope.png");
  return kExitOk;
}

}  // namespace gaitopt::cli
