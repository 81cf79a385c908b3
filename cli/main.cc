// gaitopt: optimise, then simulate, then render the gaits of Srinivasan & Ruina (Nature 2006).
#include <CLI/CLI.hpp>
#include <exception>
#include <iostream>
#include <optional>

#include "app/commands.h"
#include "build_info.h"
#include "cli/flags.h"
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
  ChooseArgs choose;
  CLI::App* choose_cmd = AddChoose(app, choose);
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
    if (*optimize) {
      opt.free_step = optimize->get_option("--free-step")->count() > 0;
      return RunOptimize(opt, command_line);
    }
    if (*simulate) return RunSimulate(sim, command_line);
    if (*render) return RunRender(ren);
    if (*collisional) {
      col.free_step = collisional->get_option("--free-step")->count() > 0;
      return RunCollisional(col);
    }
    if (*boundaries) return RunBoundaries(bounds);
    if (*map_cmd) return finish(RunMap(map, command_line));
    if (*run_cmd) return RunMainJob(run, command_line);
    if (*plot_cmd) return RunPlot(plot);
    if (*slopes_cmd) return RunSlopes(slopes, command_line);
    if (*choose_cmd) return RunChoose(choose, command_line);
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
