// gaitopt simulate: a gait file replayed in MuJoCo, its periodicity, work and Floquet multipliers.
#include <cmath>
#include <iostream>

#include "app/commands.h"
#include "app/internal.h"
#include "app/provenance.h"
#include "app/resources.h"

namespace gaitopt::cli {
namespace {

// The checks of `simulate` that need no gait, made before its file is read.
void CheckSimulateArgs(const SimulateArgs& args) {
  if (args.steps < 1 || args.steps > 100000) {
    throw UsageError("--steps = " + std::to_string(args.steps) + ": must be in [1, 100000]");
  }
  if (!(args.timestep > 0) || !std::isfinite(args.timestep) || args.timestep > 0.1) {
    throw UsageError("--timestep = " + std::to_string(args.timestep) + ": must be in (0, 0.1]");
  }
  CheckWritable(args.output);
}

// SimulateGait after its checks.
nlohmann::json ReplayChecked(const SimulateArgs& args, const GaitFile& gait, const std::string& command_line,
                             sim::ReplayReport* report) {
  const auto model = LoadModel(args.model);
  sim::ReplayOptions options;
  options.steps = args.steps;
  options.timestep = args.timestep;
  options.stop = args.stop;
  sim::ReplayReport replay = sim::Replay(*model, gait.problem, gait.decision, options);
  nlohmann::json j = ReplayJson(
      replay, options, gait.gait, gait.problem,
      MakeProvenance(command_line,
                     {{"steps", args.steps},
                      {"timestep", args.timestep},
                      {"model", args.model.empty() ? DataPath("models/point_mass_leg.xml") : args.model},
                      {"gait_provenance", gait.provenance}}));
  if (report) *report = std::move(replay);
  return j;
}

}  // namespace

nlohmann::json SimulateGait(const SimulateArgs& args, const GaitFile& gait, const std::string& command_line,
                            sim::ReplayReport* report) {
  CheckSimulateArgs(args);
  return ReplayChecked(args, gait, command_line, report);
}

int RunSimulate(const SimulateArgs& args, const std::string& command_line) {
  CheckSimulateArgs(args);
  const GaitFile gait = ReadGait(args.gait_file);
  sim::ReplayReport report;
  // Checked once, before the gait is read: what fails after it is the environment's.
  nlohmann::json j = ReplayChecked(args, gait, command_line, &report);
  if (!args.output.empty()) {
    j["gait_file"] = args.gait_file;
    WriteOutput(args.output, j.dump(1) + "\n");
  }
  PrintReplay(report, std::cout);
  return kExitOk;
}

}  // namespace gaitopt::cli
