// gaitopt: optimise, then simulate, then render the gaits of Srinivasan & Ruina (Nature 2006).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>

#include "app/commands.h"
#include "build_info.h"
#include "util/interrupt.h"
#ifdef GAITOPT_HAVE_MPI
#include "map/mpi/mpi_sweep.h"
#endif

namespace {

std::string CommandLine(int argc, char** argv) {
  std::string s;
  for (int i = 0; i < argc; ++i) s += (i ? " " : "") + std::string(argv[i]);
  return s;
}

CLI::App* AddOptimize(CLI::App& app, gaitopt::cli::OptimizeArgs& opt) {
  using namespace gaitopt::cli;
  CLI::App* optimize =
      app.add_subcommand("optimize", "Find the least-work periodic gait at speed V and step length D");
  optimize->add_option("--speed", opt.speed, "Dimensionless speed V = v / sqrt(g l_max)")->required();
  optimize->add_option("--step", opt.step, "Dimensionless step length D = d / l_max, in (0, 2)")->required();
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
  optimize
      ->add_option("--refine", opt.refine,
                   "Add grids 2N while the linear and quadratic C_inf differ by more than this (relative; "
                   "0: the grids of --knots only); the map's default")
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
                   "NLP solver: slsqp (NLopt, the paper's method on its single shooting) or ipopt (sparse "
                   "multiple shooting)")
      ->capture_default_str();
  optimize->add_option("--ipopt-option", opt.ipopt_options,
                       "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver ipopt)");
  optimize->add_option("-o,--output", opt.output, "Write the gait file (JSON) here");
  optimize->add_flag("-q,--quiet", opt.quiet, "Print nothing on success");
  optimize->add_flag("--simulate", opt.simulate, "Replay the optimised gait in MuJoCo and print the check");
  optimize->add_option("--report", opt.report, "With --simulate: write the replay report (JSON) here");
  return optimize;
}

CLI::App* AddSimulate(CLI::App& app, gaitopt::cli::SimulateArgs& sim) {
  using namespace gaitopt::cli;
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

CLI::App* AddRender(CLI::App& app, gaitopt::cli::RenderArgs& ren) {
  using namespace gaitopt::cli;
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

CLI::App* AddCollisional(CLI::App& app, gaitopt::cli::CollisionalArgs& col) {
  using namespace gaitopt::cli;
  CLI::App* collisional =
      app.add_subcommand("collisional", "Analytic costs of the collisional gaits at (V, D), as JSON");
  collisional->add_option("--speed", col.speed, "Dimensionless speed V")->required();
  collisional->add_option("--step", col.step, "Dimensionless step length D, in (0, 2)")->required();
  collisional
      ->add_option("--slope", col.slope,
                   "Ground angle G [rad], positive uphill, |G| < 0.5 (V and D along the ground)")
      ->capture_default_str();
  return collisional;
}

CLI::App* AddBoundaries(CLI::App& app, gaitopt::cli::BoundariesArgs& bounds) {
  using namespace gaitopt::cli;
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

CLI::App* AddMap(CLI::App& app, gaitopt::cli::MapArgs& map) {
  using namespace gaitopt::cli;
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
  map_cmd
      ->add_option("--piece-length", map.piece_length,
                   "Cut each D's chain in V into pieces of this many speeds, solved independently, for more "
                   "threads or MPI ranks than step lengths (0: whole chains)")
      ->capture_default_str();
  map_cmd->add_option("--jobs", map.jobs, "Worker threads (0: all cores)")->capture_default_str();
  map_cmd
      ->add_option("--solver", map.solver,
                   "NLP solver: slsqp (NLopt, the paper's method on its single shooting) or ipopt (sparse "
                   "multiple shooting)")
      ->capture_default_str();
  map_cmd->add_option("--ipopt-option", map.ipopt_options,
                      "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver ipopt)");
  map_cmd->add_option("--out", map.out_dir, "Output directory; an unfinished map there is resumed")
      ->capture_default_str();
  map_cmd->add_flag("!--no-figures", map.figures, "Skip the PNG figures");
  return map_cmd;
}

CLI::App* AddRun(CLI::App& app, gaitopt::cli::RunArgs& run) {
  using namespace gaitopt::cli;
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
                   "NLP solver: slsqp (NLopt, the paper's method on its single shooting) or ipopt (sparse "
                   "multiple shooting)")
      ->capture_default_str();
  run_cmd->add_option("--ipopt-option", run.ipopt_options,
                      "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver ipopt)");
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
  run_cmd->add_option("--width", run.width, "Video width [pixels, even]")->capture_default_str();
  run_cmd->add_option("--height", run.height, "Video height [pixels, even]")->capture_default_str();
  run_cmd->add_option("--fps", run.fps, "Video frames per second")->capture_default_str();
  run_cmd->add_option("--video-steps", run.video_steps, "Gait steps per video")->capture_default_str();
  return run_cmd;
}

CLI::App* AddSlopes(CLI::App& app, gaitopt::cli::SlopesArgs& slopes) {
  using namespace gaitopt::cli;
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
  slopes_cmd->add_option("--knots", slopes.knots, "Grid sizes N, comma separated")
      ->delimiter(',')
      ->capture_default_str();
  slopes_cmd
      ->add_option("--starts", slopes.starts,
                   "Seeded starts per grid: walking-, running-, pendular-like, then random")
      ->capture_default_str();
  slopes_cmd->add_option("--seed", slopes.seed, "Seed of the random starts")->capture_default_str();
  slopes_cmd
      ->add_option(
          "--refine", slopes.refine,
          "Add grids 2N while the linear and quadratic C_inf differ by more than this (relative; 0: off)")
      ->capture_default_str();
  slopes_cmd->add_option("--max-knots", slopes.max_knots, "Finest grid --refine may add")
      ->capture_default_str();
  slopes_cmd
      ->add_option(
          "--end-refinement", slopes.end_refinement,
          "m: the m grid intervals at each end of the stance halve toward it (0: the paper's even grid)")
      ->capture_default_str();
  slopes_cmd
      ->add_option("--jobs", slopes.jobs,
                   "Slopes solved side by side (0: all cores); the result does not depend on it")
      ->capture_default_str();
  slopes_cmd
      ->add_option("--solver", slopes.solver,
                   "NLP solver: slsqp (NLopt, the paper's method on its single shooting) or ipopt (sparse "
                   "multiple shooting)")
      ->capture_default_str();
  slopes_cmd->add_option("--ipopt-option", slopes.ipopt_options,
                         "IPOPT option NAME=VALUE, by IPOPT's own names (repeatable; with --solver ipopt)");
  slopes_cmd->add_option("--out", slopes.out_dir, "Output directory (created if missing)")
      ->capture_default_str();
  slopes_cmd->add_flag("!--no-figures", slopes.figures, "Skip fig5_slope.png");
  return slopes_cmd;
}

CLI::App* AddPlot(CLI::App& app, gaitopt::cli::PlotArgs& plot) {
  using namespace gaitopt::cli;
  CLI::App* plot_cmd = app.add_subcommand(
      "plot", "Plot a gait file's leg force, leg length and leg power over one step, on every grid solved");
  plot_cmd->add_option("gait", plot.gait_file, "Gait file written by 'gaitopt optimize -o'")->required();
  plot_cmd->add_option("-o,--output", plot.output, "Image to write (.png, .svg or .pdf)")->required();
  plot_cmd->add_option("--width", plot.width, "Image width [pixels]")->capture_default_str();
  plot_cmd->add_option("--height", plot.height, "Image height [pixels]")->capture_default_str();
  return plot_cmd;
}

// CLI11 reads an unknown first word as a stray positional and only says a subcommand is missing:
// says which it is and which there are (if `speaks`), and returns true, for such a word.
bool UnknownSubcommand(CLI::App& app, int argc, char** argv, bool speaks) {
  if (argc < 2 || argv[1][0] == '-') return false;
  std::string known;
  bool found = false;
  for (const CLI::App* sub : app.get_subcommands({})) {
    known += (known.empty() ? "" : ", ") + sub->get_name();
    found = found || sub->get_name() == argv[1];
  }
  if (!found && speaks)
    std::cerr << "gaitopt: error: unknown subcommand '" << argv[1] << "' (one of: " << known << ")\n";
  return !found;
}

}  // namespace

int main(int argc, char** argv) {
  using namespace gaitopt::cli;
  CLI::App app{
      "gaitopt: least-work periodic gaits of a point mass on a massless telescoping leg\n"
      "(Srinivasan & Ruina, Nature 2006). Units: m = g = l_max = 1."};
  app.require_subcommand(1);
  app.set_version_flag("--version", std::string("gaitopt ") + GAITOPT_VERSION + " (git " +
                                        GAITOPT_GIT_REVISION + ", " + GAITOPT_COMPILER + ")");

  OptimizeArgs opt;
  CLI::App* optimize = AddOptimize(app, opt);
  SimulateArgs sim;
  CLI::App* simulate = AddSimulate(app, sim);
  RenderArgs ren;
  CLI::App* render = AddRender(app, ren);
  CollisionalArgs col;
  CLI::App* collisional = AddCollisional(app, col);
  BoundariesArgs bounds;
  CLI::App* boundaries = AddBoundaries(app, bounds);
  MapArgs map;
  CLI::App* map_cmd = AddMap(app, map);
  RunArgs run;
  CLI::App* run_cmd = AddRun(app, run);
  SlopesArgs slopes;
  CLI::App* slopes_cmd = AddSlopes(app, slopes);
  PlotArgs plot;
  CLI::App* plot_cmd = AddPlot(app, plot);
#ifdef GAITOPT_HAVE_MPI
  // Started by mpirun or srun: MPI for the whole run, from before the command line is read, so
  // that only rank 0 reports a mistake in it. Only `map` shares its work across ranks; an error
  // on any rank ends them all (none is left waiting for the scheduler).
  std::optional<gaitopt::mpi::Session> session;
  if (gaitopt::mpi::LaunchedByMpi()) {
    try {
      session.emplace(&argc, &argv);
    } catch (const std::exception& e) {
      std::cerr << "gaitopt: error: " << e.what() << "\n";
      return kExitInternal;
    }
  }
  const bool speaks = !session || session->rank() == 0;
#else
  const bool speaks = true;
#endif

  if (UnknownSubcommand(app, argc, argv, speaks)) return kExitUsage;
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    if (e.get_exit_code() == 0) return speaks ? app.exit(e) : 0;  // --help, --version
    if (speaks) std::cerr << "gaitopt: error: " << e.what() << " (see --help)\n";
    return kExitUsage;
  }

  const std::string command_line = CommandLine(argc, argv);
#ifdef GAITOPT_HAVE_MPI
  const bool ranks = session && session->size() > 1;
  const auto finish = [&](int status) {
    if (ranks && status != kExitOk) gaitopt::mpi::Session::Abort(status);
    return status;
  };
  if (ranks && !*map_cmd) {
    // Every rank finds this, so all can end alike, without MPI_Abort.
    if (speaks) std::cerr << "gaitopt: error: only 'gaitopt map' runs on several MPI ranks\n";
    return kExitUsage;
  }
#else
  const auto finish = [](int status) { return status; };
#endif
  try {
    if (*optimize) return RunOptimize(opt, command_line);
    if (*simulate) return RunSimulate(sim, command_line);
    if (*render) return RunRender(ren);
    if (*collisional) return RunCollisional(col);
    if (*boundaries) return RunBoundaries(bounds);
    if (*map_cmd) return finish(RunMap(map, command_line));
    if (*run_cmd) return RunMainJob(run, command_line);
    if (*plot_cmd) return RunPlot(plot);
    if (*slopes_cmd) return RunSlopes(slopes, command_line);
  } catch (const UsageError& e) {
    if (speaks) std::cerr << "gaitopt: error: " << e.what() << "\n";
    return finish(kExitUsage);
  } catch (const EnvironmentError& e) {
    if (speaks) std::cerr << "gaitopt: error: " << e.what() << "\n";
    return finish(kExitEnvironment);
  } catch (const gaitopt::Interrupted&) {
    // Not a failure: the work was stopped (a map's finished cells stay on file for a resume).
    if (speaks) std::cerr << "gaitopt: interrupted\n";
    return finish(kExitInterrupted);
  } catch (const std::exception& e) {
    std::cerr << "gaitopt: internal error: " << e.what() << "\n";
    return finish(kExitInternal);
  }
  return kExitInternal;
}
