// The flags of the analytic subcommands: collisional, boundaries.
#include "cli/flags.h"

namespace gaitopt::cli {

CLI::App* AddCollisional(CLI::App& app, CollisionalArgs& col) {
  CLI::App* collisional =
      app.add_subcommand("collisional", "Analytic costs of the collisional gaits at (V, D), as JSON");
  collisional->add_option("--speed", col.speed, "Dimensionless speed V")->required();
  collisional->add_option("--step", col.step,
                          "Dimensionless step length D, in (0, 2) (not with --free-step)");
  collisional
      ->add_option("--slope", col.slope,
                   "Ground angle G [rad], positive uphill, |G| < 0.5 (V and D along the ground)")
      ->capture_default_str();
  AddSwingCostFlag(collisional, col.swing_cost);
  collisional
      ->add_option("--free-step", col.free_step_range,
                   "[A:B]: the step length D in A:B each gait would choose with the swing cost, instead of "
                   "--step")
      ->expected(0, 1)
      ->capture_default_str();
  return collisional;
}

CLI::App* AddBoundaries(CLI::App& app, BoundariesArgs& bounds) {
  CLI::App* boundaries =
      app.add_subcommand("boundaries", "Analytic gait-map boundaries (V at each D), as CSV");
  boundaries->add_option("--step-lengths,--steps", bounds.steps, "Step lengths D: start:stop:count or a,b,c")
      ->capture_default_str();
  boundaries->add_option("-o,--output", bounds.output, "Write the CSV here (default: standard output)");
  boundaries->add_option("--jobs", bounds.jobs, "Worker threads (0: all cores)")->capture_default_str();
  boundaries->add_option("--slope", bounds.slope, "Ground angle G [rad], positive uphill, |G| < 0.5")
      ->capture_default_str();
  return boundaries;
}

}  // namespace gaitopt::cli
