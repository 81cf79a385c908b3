// The flags of the sweeps of the optimiser: map, run, slopes.
#include "cli/flags.h"

namespace gaitopt::cli {

CLI::App* AddMap(CLI::App& app, MapArgs& map) {
  CLI::App* map_cmd = app.add_subcommand(
      "map", "Sweep the optimiser over (V, D), compare with the analytic map, draw Fig. 3 and 4");
  map_cmd->add_option("--speeds", map.speeds, "Speeds: start:stop:count (ends included) or a,b,c")
      ->capture_default_str();
  map_cmd->add_option("--step-lengths,--steps", map.steps, "Step lengths D: start:stop:count or a,b,c")
      ->capture_default_str();
  map_cmd
      ->add_option("--curve-steps", map.curve_steps, "Step lengths of the Fig. 4 cost curves ('' for none)")
      ->capture_default_str();
  map_cmd->add_option("--knots", map.knots, "Grid sizes N, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  map_cmd
      ->add_option(
          "--starts", map.starts,
          "Seeded starts on the coarsest grid of each cell: walking-, running-, pendular-like, then random")
      ->capture_default_str();
  map_cmd->add_option("--seed", map.seed, "Seed of the random starts")->capture_default_str();
  map_cmd
      ->add_option(
          "--refine", map.refine,
          "Add grids 2N while the linear and quadratic C_inf differ by more than this (relative; 0: off)")
      ->capture_default_str();
  map_cmd->add_option("--max-knots", map.max_knots, "Finest grid --refine may add")->capture_default_str();
  map_cmd->add_option("--force-max", map.force_max, "Upper bound F_max on the leg force [body weights]")
      ->capture_default_str();
  map_cmd->add_option("--smoothing", map.smoothing, "c of the smoothing width delta = c min(1, (V/V_s)^4) h")
      ->capture_default_str();
  map_cmd->add_option("--smoothing-speed", map.smoothing_speed, "V_s of the smoothing width (0: delta = c h)")
      ->capture_default_str();
  map_cmd
      ->add_option(
          "--end-refinement", map.end_refinement,
          "m: the m grid intervals at each end of the stance halve toward it (0: the paper's even grid)")
      ->capture_default_str();
  map_cmd
      ->add_option("--slope", map.slope,
                   "Ground angle G [rad], positive uphill, |G| < 0.5 (V and D along the ground)")
      ->capture_default_str();
  AddSwingCostFlag(map_cmd, map.swing_cost);
  AddTendonStiffnessFlag(map_cmd, map.tendon_stiffness);
  map_cmd
      ->add_option("--piece-length", map.piece_length,
                   "Cut each D's chain in V into pieces of this many speeds, solved independently, for more "
                   "threads or MPI ranks than step lengths (0: whole chains)")
      ->capture_default_str();
  map_cmd->add_option("--jobs", map.jobs, "Worker threads (0: all cores)")->capture_default_str();
  map_cmd
      ->add_option("--solver", map.solver,
                   "NLP solver: auto (IPOPT where this build has it, SLSQP where IPOPT fails), slsqp (NLopt, "
                   "the paper's method on its single shooting) or ipopt (sparse multiple shooting)")
      ->capture_default_str();
  map_cmd->add_option(
      "--ipopt-option", map.ipopt_options,
      "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver auto or ipopt)");
  map_cmd->add_option("--out", map.out_dir, "Output directory; an unfinished map there is resumed")
      ->capture_default_str();
  map_cmd->add_flag("!--no-figures", map.figures, "Skip the PNG figures");
  return map_cmd;
}

CLI::App* AddRun(CLI::App& app, RunArgs& run) {
  CLI::App* run_cmd = app.add_subcommand("run",
                                         "The main job: optimise, simulate and render the three canonical "
                                         "gaits, the map and the figures, with DIR/report.md");
  run_cmd->add_option("--out", run.out_dir, "Output directory (created if missing)")->capture_default_str();
  run_cmd->add_option("--knots", run.knots, "Grid sizes N, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  run_cmd
      ->add_option("--starts", run.starts,
                   "Seeded starts per grid: walking-, running-, pendular-like, then random")
      ->capture_default_str();
  run_cmd->add_option("--seed", run.seed, "Seed of the random starts")->capture_default_str();
  run_cmd
      ->add_option(
          "--end-refinement", run.end_refinement,
          "m: the m grid intervals at each end of the stance halve toward it (0: the paper's even grid)")
      ->capture_default_str();
  run_cmd
      ->add_option("--refine", run.refine,
                   "Canonical gaits: add grids 2N while the linear and quadratic C_inf differ by more than "
                   "this (relative; 0: off)")
      ->capture_default_str();
  run_cmd->add_option("--max-knots", run.max_knots, "Finest grid --refine may add")->capture_default_str();
  run_cmd
      ->add_option("--solver", run.solver,
                   "NLP solver: auto (IPOPT where this build has it, SLSQP where IPOPT fails), slsqp (NLopt, "
                   "the paper's method on its single shooting) or ipopt (sparse multiple shooting)")
      ->capture_default_str();
  run_cmd->add_option(
      "--ipopt-option", run.ipopt_options,
      "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver auto or ipopt)");
  run_cmd->add_option("--map-speeds", run.map_speeds, "Speeds of the coarse map")->capture_default_str();
  run_cmd->add_option("--map-steps", run.map_steps, "Step lengths of the coarse map")->capture_default_str();
  run_cmd->add_flag("!--no-map", run.map, "Skip the map and Fig. 3 and 4");
  run_cmd
      ->add_option("--slope", run.slope,
                   "Ground angle G [rad] of the canonical gaits and the map, positive uphill, |G| < 0.5")
      ->capture_default_str();
  run_cmd
      ->add_option("--slope-gaits", run.slope_gaits,
                   "Also the walk at V = D = 0.5 uphill at +G and downhill at -G [rad], with videos (0: not)")
      ->capture_default_str();
  run_cmd
      ->add_option("--work-weights", run.work_weights,
                   "B1,B2: every gait's objective C_w = (B1 W+ + B2 |W-|)/D (1,0: the paper's C)")
      ->delimiter(',')
      ->capture_default_str();
  AddSwingCostFlag(run_cmd, run.swing_cost);
  AddTendonStiffnessFlag(run_cmd, run.tendon_stiffness);
  run_cmd
      ->add_option("--chosen-speed", run.chosen_speed,
                   "Also the gait a biped would choose at this V, its step free (0: not)")
      ->capture_default_str();
  run_cmd
      ->add_option("--chosen-swing-cost", run.chosen_swing_cost,
                   "c[,k] of the swing cost that chooses that gait's step (k = 4 where not given)")
      ->delimiter(',')
      ->expected(1, 2)
      ->capture_default_str();
  run_cmd
      ->add_option(
          "--tendon-gait", run.tendon_gait,
          "V,D,k: also a gait with a series tendon of stiffness k at (V, D), the muscle's work its cost "
          "(0: not)")
      ->delimiter(',')
      ->expected(1, 3)
      ->capture_default_str();
  run_cmd->add_option("--width", run.width, "Video width [pixels, even]")->capture_default_str();
  run_cmd->add_option("--height", run.height, "Video height [pixels, even]")->capture_default_str();
  run_cmd->add_option("--fps", run.fps, "Video frames per second")->capture_default_str();
  run_cmd->add_option("--video-steps", run.video_steps, "Gait steps per video")->capture_default_str();
  return run_cmd;
}

CLI::App* AddSlopes(CLI::App& app, SlopesArgs& slopes) {
  CLI::App* slopes_cmd = app.add_subcommand("slopes",
                                            "The least-work gait against the ground's slope at fixed (V, D), "
                                            "with Fig. 5 (slopes.csv, fig5_slope.png)");
  slopes_cmd->add_option(
      "--speed", slopes.speed,
      "Dimensionless speed V along the ground (with --step; neither: V, D = 0.45, 0.65 and 1.1, 1.2)");
  slopes_cmd->add_option("--step", slopes.step, "Dimensionless step length D along the ground, in (0, 2)");
  slopes_cmd
      ->add_option("--slopes", slopes.slopes, "Slopes G [rad]: start:stop:count or a,b,c, each |G| < 0.5")
      ->capture_default_str();
  slopes_cmd
      ->add_option("--work-weights", slopes.work_weights,
                   "B1,B2 of C_w = (B1 W+ + B2 |W-|)/D; Margaria's muscle efficiencies by default (1,0: the "
                   "paper's C)")
      ->delimiter(',')
      ->capture_default_str();
  AddSwingCostFlag(slopes_cmd, slopes.swing_cost);
  AddTendonStiffnessFlag(slopes_cmd, slopes.tendon_stiffness);
  AddSweepSolveFlags(slopes_cmd, slopes, "Slopes");
  slopes_cmd->add_option("--out", slopes.out_dir, "Output directory (created if missing)")
      ->capture_default_str();
  slopes_cmd->add_flag("!--no-figures", slopes.figures, "Skip fig5_slope.png");
  return slopes_cmd;
}

CLI::App* AddChoose(CLI::App& app, ChooseArgs& choose) {
  CLI::App* cmd = app.add_subcommand(
      "choose",
      "The gait a biped would choose at each speed: the free step with the swing cost, with Fig. 6 "
      "(choose.csv, choose.json, fig6_choose.png)");
  cmd->add_option("--speeds", choose.speeds, "Speeds V: start:stop:count or a,b,c")->capture_default_str();
  cmd->add_option("--swing-cost", choose.swing_cost,
                  "c[,k]: a leg-swing power c f^k per unit weight at the step frequency f = V/D, C_swing = "
                  "c f^k / V added to the objective (k = 4 where not given)")
      ->delimiter(',')
      ->expected(1, 2)
      ->required();
  cmd->add_option("--free-step", choose.free_step_range, "A:B, the bounds of the step length D")
      ->capture_default_str();
  cmd->add_option("--slope", choose.slope, "Ground angle G [rad], positive uphill, |G| < 0.5")
      ->capture_default_str();
  cmd->add_option("--work-weights", choose.work_weights,
                  "B1,B2 of C_w = (B1 W+ + B2 |W-|)/D (1,0: the paper's C; Margaria's 4,0.8333)")
      ->delimiter(',')
      ->capture_default_str();
  AddTendonStiffnessFlag(cmd, choose.tendon_stiffness);
  AddSweepSolveFlags(cmd, choose, "Speeds");
  cmd->add_option("--out", choose.out_dir, "Output directory (created if missing)")->capture_default_str();
  cmd->add_flag("!--no-figures", choose.figures, "Skip fig6_choose.png");
  return cmd;
}

}  // namespace gaitopt::cli
