// Private to the CLI: each subcommand's flags, bound to its argument struct (app/commands.h, whose
// defaults --help shows). Each Add* adds its subcommand to `app` and returns it.
#ifndef GAITOPT_CLI_FLAGS_H_
#define GAITOPT_CLI_FLAGS_H_

#include <CLI/CLI.hpp>

#include "app/commands.h"

namespace gaitopt::cli {

// --swing-cost c[,k], shared by the optimising subcommands and `collisional` (flags_gait.cc).
void AddSwingCostFlag(CLI::App* subcommand, std::vector<double>& swing_cost);

// One gait: optimise it, replay it, render it, plot it (flags_gait.cc).
CLI::App* AddOptimize(CLI::App& app, OptimizeArgs& opt);
CLI::App* AddSimulate(CLI::App& app, SimulateArgs& sim);
CLI::App* AddRender(CLI::App& app, RenderArgs& ren);
CLI::App* AddPlot(CLI::App& app, PlotArgs& plot);

// The analytic collisional gaits and the map's boundaries (flags_analytic.cc).
CLI::App* AddCollisional(CLI::App& app, CollisionalArgs& col);
CLI::App* AddBoundaries(CLI::App& app, BoundariesArgs& bounds);

// Sweeps of the optimiser: the map, the main job, the slopes (flags_sweeps.cc).
CLI::App* AddMap(CLI::App& app, MapArgs& map);
CLI::App* AddRun(CLI::App& app, RunArgs& run);
CLI::App* AddSlopes(CLI::App& app, SlopesArgs& slopes);

}  // namespace gaitopt::cli

#endif  // GAITOPT_CLI_FLAGS_H_
