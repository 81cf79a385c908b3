// gaitopt optimize: the least-work periodic gait at (V, D), its gait file and summary.
#include <iostream>

#include "app/commands.h"
#include "app/internal.h"
#include "app/provenance.h"
#include "app/solver.h"

namespace gaitopt::cli {

namespace {

// --step is required unless D is free, and then refused.
void CheckStep(const OptimizeArgs& args) {
  if (args.free_step && !std::isnan(args.step))
    throw UsageError("--free-step: the step length is what it finds; leave out --step");
  if (!args.free_step && std::isnan(args.step)) throw UsageError("--step: required (or --free-step)");
}

// The problem's point: D is the solve's with the free step.
ProblemPoint PointOf(const OptimizeArgs& args) {
  return {args.speed, args.free_step ? 0.0 : args.step, args.slope};
}

}  // namespace

std::pair<GaitProblem, SolveOptions> OptimizeSetup(const OptimizeArgs& args) {
  CheckStep(args);
  ProblemSetup setup = BuildProblems(ProblemArgsOf(args, {PointOf(args)}));
  return {std::move(setup.problems.front()), std::move(setup.options)};
}

int RunOptimize(const OptimizeArgs& args, const std::string& command_line) {
  CheckStep(args);
  // The problem's flags, then the files, then the solver's.
  std::unique_ptr<sim::Model> model;
  OwnChecks files;
  files.before_solver = [&] {
    CheckWritable(args.output);
    if (!args.report.empty() && !args.simulate) throw UsageError("--report needs --simulate");
    CheckWritable(args.report);
    if (args.simulate) model = LoadModel("");
  };
  const ProblemSetup setup = BuildProblems(ProblemArgsOf(args, {PointOf(args)}), files);
  const GaitProblem& problem = setup.problems.front();
  const SolveOptions& options = setup.options;

  const OptimizeResult result = Optimize(problem, options);
  const std::vector<std::string> warnings = OptimizeWarnings(result);
  // A solve that did not converge leaves no gait file: it holds no gait.
  if (!args.output.empty() && result.status == SolveStatus::kConverged)
    WriteOutput(args.output, OptimizeGaitJson(result, command_line).dump(1) + "\n");
  if (!args.quiet || result.status != SolveStatus::kConverged) PrintSummary(result, std::cout);
  PrintWarnings(warnings, "");
  if (!args.output.empty() && result.status != SolveStatus::kConverged)
    std::cerr << "gaitopt: " << args.output << " not written: the solve "
              << (result.status == SolveStatus::kInfeasible ? "ended infeasible" : "failed") << "\n";
  if (args.simulate && result.status == SolveStatus::kConverged) {
    const sim::ReplayOptions replay_options;
    const sim::ReplayReport report = sim::Replay(*model, result.problem, result.z, replay_options);
    if (!args.report.empty()) {
      const nlohmann::json j = ReplayJson(report, replay_options, result.features.label, problem,
                                          MakeProvenance(command_line, OptionsJson(problem, result.options)));
      WriteOutput(args.report, j.dump(1) + "\n");
    }
    PrintReplay(report, std::cout);
  }
  return ExitStatus(result.status);
}

}  // namespace gaitopt::cli
