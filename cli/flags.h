// Private to the CLI: each subcommand's flags, bound to its argument struct (app/commands.h, whose
// defaults --help shows). Each Add* adds its subcommand to `app` and returns it.
#ifndef GAITOPT_CLI_FLAGS_H_
#define GAITOPT_CLI_FLAGS_H_

#include <CLI/CLI.hpp>

#include "app/commands.h"

namespace gaitopt::cli {

// --swing-cost c[,k], shared by the optimising subcommands and `collisional` (flags_gait.cc).
void AddSwingCostFlag(CLI::App* subcommand, std::vector<double>& swing_cost);
// --tendon-stiffness k of the optimising subcommands (flags_gait.cc).
void AddTendonStiffnessFlag(CLI::App* subcommand, double& tendon_stiffness);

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
// The chosen gait against speed (flags_sweeps.cc).
CLI::App* AddChoose(CLI::App& app, ChooseArgs& choose);

// The grids, starts, refinement, threads and solver of a sweep of independent optimisations
// (slopes, choose), `what` naming its items in --jobs' help.
template <class Args>
void AddSweepSolveFlags(CLI::App* cmd, Args& a, const std::string& what) {
  cmd->add_option("--knots", a.knots, "Grid sizes N, comma separated")->delimiter(',')->capture_default_str();
  cmd->add_option("--starts", a.starts,
                  "Seeded starts per grid: walking-, running-, pendular-like, then random")
      ->capture_default_str();
  cmd->add_option("--seed", a.seed, "Seed of the random starts")->capture_default_str();
  cmd->add_option(
         "--refine", a.refine,
         "Add grids 2N while the linear and quadratic C_inf differ by more than this (relative; 0: off)")
      ->capture_default_str();
  cmd->add_option("--max-knots", a.max_knots, "Finest grid --refine may add")->capture_default_str();
  cmd->add_option(
         "--end-refinement", a.end_refinement,
         "m: the m grid intervals at each end of the stance halve toward it (0: the paper's even grid)")
      ->capture_default_str();
  cmd->add_option("--jobs", a.jobs,
                  what + " solved side by side (0: all cores); the result does not depend on it")
      ->capture_default_str();
  cmd->add_option("--solver", a.solver,
                  "NLP solver: auto (IPOPT where this build has it, SLSQP where IPOPT fails), slsqp (NLopt, "
                  "the paper's method on its single shooting) or ipopt (sparse multiple shooting)")
      ->capture_default_str();
  cmd->add_option("--ipopt-option", a.ipopt_options,
                  "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver auto or ipopt)");
}

}  // namespace gaitopt::cli

#endif  // GAITOPT_CLI_FLAGS_H_
