// gaitopt choose: the gait a biped would choose at each speed, the free-step optimum with the
// swing cost beside the analytic free step, the speeds where the chosen gait changes and the power
// law of the chosen walking step in speed (docs/swing-cost.md, "The chosen gait").
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <mutex>
#include <sstream>

#include "app/choose.h"
#include "app/commands.h"
#include "app/internal.h"
#include "app/progress.h"
#include "app/provenance.h"
#include "app/ranges.h"
#include "app/solver.h"
#include "app/subprocess.h"
#include "optimize/optimize.h"
#include "util/parallel.h"

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// What `choose` solves, once its arguments are checked.
struct ChoosePlan {
  std::vector<double> speeds;
  std::vector<GaitProblem> problems;  // one per speed, D free
  SolveOptions options;
  int jobs = 1;
};

// Every check before the first solve; the output directory made.
ChoosePlan PlanChoose(const ChooseArgs& args) {
  ChoosePlan plan;
  if (args.swing_cost.empty()) throw UsageError("--swing-cost: required (c or c,k)");
  // Increasing: the gait changes are read between neighbouring speeds.
  plan.speeds = ParseIncreasing("--speeds", args.speeds);
  std::vector<ProblemPoint> points;
  for (const double v : plan.speeds) points.push_back({v, 0.0, args.slope});
  ProblemSetup setup = BuildProblems(ProblemArgsOf(args, std::move(points)));
  plan.problems = std::move(setup.problems);
  plan.options = std::move(setup.options);
  plan.jobs = Jobs(args.jobs);
  plan.options.jobs = 1;  // the speeds run side by side instead
  CheckOutputDir((fs::path(args.out_dir) / "gaits").string(),
                 (fs::path(args.out_dir) / "choose.csv").string());
  return plan;
}

// Each speed solved on its own (multi-start, no warm start from a neighbour), so that a row does
// not depend on --jobs or on the speeds around it.
std::vector<ChooseRow> SolveSpeeds(const ChoosePlan& plan) {
  std::vector<ChooseRow> rows(plan.speeds.size());
  ProgressPrinter progress("choose", "speeds");
  SweepProgress state;
  state.total = static_cast<int>(rows.size());
  std::mutex mutex;
  const auto t0 = std::chrono::steady_clock::now();
  ParallelFor(static_cast<int>(rows.size()), plan.jobs, [&](int i) {
    ChooseRow& row = rows[i];
    row.speed = plan.speeds[i];
    row.result = Optimize(plan.problems[i], plan.options);
    row.analytic = row.result.free_step_analytic;
    const std::lock_guard<std::mutex> lock(mutex);
    ++state.done;
    if (row.result.status != SolveStatus::kConverged) ++state.failed;
    state.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    progress(state);
  });
  return rows;
}

// The gait file of each converged row (its name set in the row), and choose.csv.
std::string WriteGaitsAndTable(std::vector<ChooseRow>& rows, const ChooseArgs& args,
                               const std::string& command_line) {
  const auto path = [&](const std::string& name) { return (fs::path(args.out_dir) / name).string(); };
  std::ostringstream csv;
  csv << "speed,gait,status,step,cost,cost_swing,objective,answer,answer_objective,answer_objective_error,"
         "analytic_gait,analytic_step,analytic_cost,analytic_objective,step_error,objective_relative_error,"
         "at_lower_bound,at_upper_bound,max_violation,knots,seconds,gait_file\n";
  for (ChooseRow& row : rows) {
    const OptimizeResult& r = row.result;
    const bool ok = r.status == SolveStatus::kConverged;
    const GaitProblem& p = r.problem;
    std::optional<double> step, cost, swing, objective, answer, answer_objective, error, step_error, relative;
    if (ok) {
      char name[64];
      std::snprintf(name, sizeof name, "gaits/choose_V%.4f.json", row.speed);
      row.gait_file = name;
      const nlohmann::json provenance = MakeProvenance(command_line, OptionsJson(p, r.options));
      WriteOutput(path(row.gait_file), GaitJson(r, provenance, OptimizeWarnings(r)).dump(1) + "\n");
      step = p.step_length;
      cost = r.trajectory.cost;
      swing = p.swing_cost_per_distance();
      objective = r.trajectory.cost_weighted + *swing;
      answer = AnswerCost(r).value;
      answer_objective = r.answer_objective->value;
      error = r.answer_objective->estimated_error;
      if (row.analytic) {
        step_error = *step - row.analytic->optimum.step_length;
        relative = (*answer_objective - row.analytic->optimum.cost) /
                   CostErrorScale(row.analytic->optimum.cost, p.slope);
      }
    }
    const FreeStepChoice* a = row.analytic ? &row.analytic->optimum : nullptr;
    csv << Precise(row.speed) << "," << (ok ? GaitLabelName(r.features.label) : "") << ","
        << SolveStatusName(r.status) << "," << Precise(step) << "," << Precise(cost) << "," << Precise(swing)
        << "," << Precise(objective) << "," << Precise(answer) << "," << Precise(answer_objective) << ","
        << Precise(error) << "," << (a ? GaitLabelName(a->gait) : "") << ","
        << Precise(a ? std::optional(a->step_length) : std::nullopt) << ","
        << Precise(a ? std::optional(a->cost_work) : std::nullopt) << ","
        << Precise(a ? std::optional(a->cost) : std::nullopt) << "," << Precise(step_error) << ","
        << Precise(relative) << "," << (ok && StepOnLowerBound(p) ? "true" : "false") << ","
        << (ok && StepOnUpperBound(p) ? "true" : "false") << "," << Precise(r.max_violation) << ",";
    for (size_t g = 0; g < r.options.intervals.size(); ++g) csv << (g ? " " : "") << r.options.intervals[g];
    csv << "," << Precise(r.seconds) << "," << row.gait_file << "\n";
  }
  return csv.str();
}

// The analytic free step at each speed, each gait where it exists in the step range: the figure's
// curves.
std::string AnalyticCsv(const std::vector<ChooseRow>& rows) {
  std::ostringstream csv;
  csv << "speed,gait,optimal,step,cost,objective\n";
  for (const ChooseRow& row : rows) {
    if (!row.analytic) continue;
    const FreeStepGaits& a = *row.analytic;
    for (const auto* g : {&a.walking, &a.pendular_running, &a.impulsive_running}) {
      if (!*g) continue;
      const FreeStepChoice& c = **g;
      csv << Precise(row.speed) << "," << GaitLabelName(c.gait) << ","
          << (c.gait == a.optimum.gait ? "true" : "false") << "," << Precise(c.step_length) << ","
          << Precise(c.cost_work) << "," << Precise(c.cost) << "\n";
    }
  }
  return csv.str();
}

}  // namespace

int RunChoose(const ChooseArgs& args, const std::string& command_line) {
  const ChoosePlan plan = PlanChoose(args);
  const auto path = [&](const std::string& name) { return (fs::path(args.out_dir) / name).string(); };
  std::vector<ChooseRow> rows = SolveSpeeds(plan);
  const std::string csv = WriteGaitsAndTable(rows, args, command_line);
  const nlohmann::json summary =
      ChooseSummary(rows, plan.problems.front(), args, SolverName(plan.options), command_line);
  WriteOutput(path("choose.csv"), csv);
  WriteOutput(path("choose_analytic.csv"), AnalyticCsv(rows));
  WriteOutput(path("choose.json"), summary.dump(1) + "\n");
  PrintChoose(summary, args.out_dir);
  if (args.figures) DrawFigure("fig6_choose.py", args.out_dir, "fig6_choose.png");
  return kExitOk;
}

}  // namespace gaitopt::cli
