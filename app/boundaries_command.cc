// gaitopt boundaries: the analytic gait-map boundaries (V at each D), as CSV.
#include <cmath>
#include <iostream>

#include "app/commands.h"
#include "app/internal.h"
#include "app/ranges.h"
#include "io/gait_file.h"

namespace gaitopt::cli {
namespace {

std::string BoundariesCsv(const std::vector<double>& steps, const std::vector<GaitBoundaries>& b) {
  std::string csv = kBoundariesHeader;
  for (size_t i = 0; i < steps.size(); ++i) csv += BoundariesRow(steps[i], b[i]);
  return csv;
}

}  // namespace

std::pair<std::vector<double>, std::vector<GaitBoundaries>> BoundariesTable(const BoundariesArgs& args) {
  std::vector<double> steps = ParseValues("--step-lengths", args.steps);
  CheckSteps(steps, "--steps");
  if (!(std::isfinite(args.slope) && std::abs(args.slope) < 0.5))
    throw UsageError("--slope = " + Num(args.slope) + ": must lie in (-0.5, 0.5) radians");
  std::vector<GaitBoundaries> boundaries = Boundaries(steps, Jobs(args.jobs), args.slope);
  return {std::move(steps), std::move(boundaries)};
}

int RunBoundaries(const BoundariesArgs& args) {
  // The step lengths before the output path, as BoundariesTable checks them again.
  CheckSteps(ParseValues("--step-lengths", args.steps), "--steps");
  CheckWritable(args.output);
  const auto [steps, boundaries] = BoundariesTable(args);
  const std::string csv = BoundariesCsv(steps, boundaries);
  if (args.output.empty()) {
    std::cout << csv;
  } else {
    WriteOutput(args.output, csv);
  }
  return kExitOk;
}

}  // namespace gaitopt::cli
