// The flags of the subcommands on one gait: optimize, simulate, render, plot.
#include "cli/flags.h"

namespace gaitopt::cli {

void AddSwingCostFlag(CLI::App* subcommand, std::vector<double>& swing_cost) {
  subcommand
      ->add_option("--swing-cost", swing_cost,
                   "c[,k]: a leg-swing power c f^k per unit weight at the step frequency f = V/D, C_swing = "
                   "c f^k / V added to the objective (k = 4 where not given; 0: the paper's)")
      ->delimiter(',')
      ->expected(1, 2)
      ->capture_default_str();
}

void AddTendonStiffnessFlag(CLI::App* subcommand, double& tendon_stiffness) {
  subcommand
      ->add_option("--tendon-stiffness", tendon_stiffness,
                   "k: a linear tendon of stiffness k l_max/(m g) in series with the muscle, the cost the "
                   "muscle's work (inf: the paper's rigid leg)")
      ->capture_default_str();
}

CLI::App* AddOptimize(CLI::App& app, OptimizeArgs& opt) {
  CLI::App* optimize =
      app.add_subcommand("optimize", "Find the least-work periodic gait at speed V and step length D");
  optimize->add_option("--speed", opt.speed, "Dimensionless speed V = v / sqrt(g l_max)")->required();
  optimize->add_option("--step", opt.step,
                       "Dimensionless step length D = d / l_max, in (0, 2) (required, or --free-step)");
  optimize
      ->add_option("--free-step", opt.free_step_range,
                   "[A:B]: D a decision variable in A:B instead of --step, the objective with --swing-cost "
                   "choosing it")
      ->expected(0, 1)
      ->capture_default_str();
  optimize->add_option("--knots", opt.knots, "Grid sizes N, comma separated, solved coarse to fine")
      ->delimiter(',')
      ->capture_default_str();
  optimize
      ->add_option("--starts", opt.starts,
                   "Seeded starts per grid: walking-, running-, pendular-like, then random")
      ->capture_default_str();
  optimize->add_option("--seed", opt.seed, "Seed of the random starts")->capture_default_str();
  optimize->add_option("--force-max", opt.force_max, "Upper bound F_max on the leg force [body weights]")
      ->capture_default_str();
  optimize
      ->add_option("--force-min", opt.force_min, "Lower bound F_min on the leg force (< 0 allows tension)")
      ->capture_default_str();
  optimize->add_option("--min-stance", opt.min_stance, "Lower bound epsilon on the stance time")
      ->capture_default_str();
  optimize->add_option("--smoothing", opt.smoothing, "c of the smoothing width delta = c min(1, (V/V_s)^4) h")
      ->capture_default_str();
  optimize
      ->add_option("--smoothing-speed", opt.smoothing_speed, "V_s of the smoothing width (0: delta = c h)")
      ->capture_default_str();
  optimize
      ->add_option(
          "--end-refinement", opt.end_refinement,
          "m: the m grid intervals at each end of the stance halve toward it (0: the paper's even grid)")
      ->capture_default_str();
  optimize
      ->add_option("--slope", opt.slope,
                   "Ground angle G [rad], positive uphill, |G| < 0.5; V and D are measured along the ground")
      ->capture_default_str();
  optimize
      ->add_option("--work-weights", opt.work_weights,
                   "B1,B2: the objective C_w = (B1 W+ + B2 |W-|)/D (1,0: the paper's C; Margaria's 4,0.8333)")
      ->delimiter(',')
      ->capture_default_str();
  AddSwingCostFlag(optimize, opt.swing_cost);
  AddTendonStiffnessFlag(optimize, opt.tendon_stiffness);
  optimize
      ->add_option("--refine", opt.refine,
                   "Add grids 2N while the linear and quadratic C_inf differ by more than this (relative; "
                   "0: the grids of --knots only)")
      ->capture_default_str();
  optimize->add_option("--max-knots", opt.max_knots, "Finest grid --refine may add")->capture_default_str();
  optimize
      ->add_option("--jobs", opt.jobs,
                   "Threads for the independent starts (0: all cores); the result does not depend on it")
      ->capture_default_str();
  optimize
      ->add_option("--max-evaluations", opt.max_evaluations,
                   "Objective evaluations per solve (0: 300 + 40 N, four times that on a slope)")
      ->capture_default_str();
  optimize
      ->add_option("--solver", opt.solver,
                   "NLP solver: auto (IPOPT where this build has it, SLSQP where IPOPT fails), slsqp (NLopt, "
                   "the paper's method on its single shooting) or ipopt (sparse multiple shooting)")
      ->capture_default_str();
  optimize->add_option(
      "--ipopt-option", opt.ipopt_options,
      "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver auto or ipopt)");
  optimize->add_option("-o,--output", opt.output, "Write the gait file (JSON) here");
  optimize->add_flag("-q,--quiet", opt.quiet, "Print nothing on success");
  optimize->add_flag("--simulate", opt.simulate, "Replay the optimised gait in MuJoCo and print the check");
  optimize->add_option("--report", opt.report, "With --simulate: write the replay report (JSON) here");
  return optimize;
}

CLI::App* AddSimulate(CLI::App& app, SimulateArgs& sim) {
  CLI::App* simulate =
      app.add_subcommand("simulate", "Replay a gait file in MuJoCo: periodicity, work, Floquet multipliers");
  simulate->add_option("gait", sim.gait_file, "Gait file written by 'gaitopt optimize -o'")->required();
  simulate->add_option("--steps", sim.steps, "Gait steps replayed open loop")->capture_default_str();
  simulate
      ->add_option(
          "--timestep", sim.timestep,
          "Largest RK4 step (each grid interval gets a whole number, more where its force changes fast)")
      ->capture_default_str();
  simulate->add_option("--model", sim.model, "MJCF model (default: the shipped models/point_mass_leg.xml)");
  simulate->add_option("-o,--output", sim.output, "Write the replay report (JSON) here");
  return simulate;
}

CLI::App* AddRender(CLI::App& app, RenderArgs& ren) {
  CLI::App* render =
      app.add_subcommand("render", "Render a gait file off-screen to an MP4 (and a stroboscopic PNG)");
  render->add_option("gait", ren.gait_file, "Gait file written by 'gaitopt optimize -o'")->required();
  render->add_option("-o,--output", ren.output, "MP4 to write")->required();
  render->add_option("--still", ren.still,
                     "Also write a stroboscopic PNG of two steps here, --width x --height");
  render->add_option("--steps", ren.steps, "Gait steps shown")->capture_default_str();
  render->add_option("--width", ren.width, "Frame width [pixels, even]")->capture_default_str();
  render->add_option("--height", ren.height, "Frame height [pixels, even]")->capture_default_str();
  render->add_option("--fps", ren.fps, "Frames per second")->capture_default_str();
  render
      ->add_option(
          "--slowmo", ren.slowmo,
          "Video seconds per dimensionless time unit sqrt(l_max/g); 0: per gait, a video of at least 4 s "
          "with every stance on screen")
      ->capture_default_str();
  render->add_option("--camera", ren.camera, "follow (the mass) or fixed (all steps in view)")
      ->check(CLI::IsMember({"follow", "fixed"}))
      ->capture_default_str();
  render->add_option("--model", ren.model, "MJCF model (default: the shipped models/point_mass_leg.xml)");
  return render;
}

CLI::App* AddPlot(CLI::App& app, PlotArgs& plot) {
  CLI::App* plot_cmd = app.add_subcommand(
      "plot", "Plot a gait file's leg force, leg length and leg power over one step, on every grid solved");
  plot_cmd->add_option("gait", plot.gait_file, "Gait file written by 'gaitopt optimize -o'")->required();
  plot_cmd->add_option("-o,--output", plot.output, "Image to write (.png, .svg or .pdf)")->required();
  plot_cmd->add_option("--width", plot.width, "Image width [pixels]")->capture_default_str();
  plot_cmd->add_option("--height", plot.height, "Image height [pixels]")->capture_default_str();
  return plot_cmd;
}

}  // namespace gaitopt::cli
