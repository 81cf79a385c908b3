// gaitopt map: the optimiser's sweep over (V, D), resumable, beside the analytic map, its
// boundaries and Fig. 4's curves; the figures by scripts/figures.py.
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iostream>
#include <set>
#include <tuple>

#include "app/commands.h"
#include "app/internal.h"
#include "app/progress.h"
#include "app/ranges.h"
#include "app/resources.h"
#include "app/solver.h"
#include "app/subprocess.h"
#include "io/gait_file.h"
#include "map/map_summary.h"
#include "map/process_sweep.h"
#include "map/sweep.h"
#ifdef GAITOPT_HAVE_MPI
#include "map/mpi/mpi_sweep.h"
#endif

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// Under mpirun every rank solves and rank 0 alone schedules and writes (mpi/mpi_sweep.h).
#ifdef GAITOPT_HAVE_MPI
bool Distributed() {
  return mpi::Size() > 1;
}
bool Root() {
  return mpi::Rank() == 0;
}
#else
bool Distributed() {
  return false;
}
bool Root() {
  return true;
}
#endif

// The figures script gaitopt ships.
std::string FiguresScript() {
  return DataPath("scripts/figures.py");
}

std::string PathIn(const MapArgs& args, const char* name) {
  return (fs::path(args.out_dir) / name).string();
}

// The first line of `path`, or empty if it cannot be read.
std::string FirstLine(const std::string& path) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  return line;
}

// A sweep's progress line on stderr (ProgressPrinter), or none where quiet.
std::function<void(const SweepProgress&)> Progress(const char* name, bool quiet) {
  if (quiet) return {};
  return ProgressPrinter(name);
}

// Each worker's share of a run's cells per sweep, for summary.json: `key` names the worker (an MPI
// rank, a worker process).
nlohmann::json LoadsJson(const std::vector<std::vector<WorkerLoad>>& loads,
                         const std::vector<const char*>& names, const char* key) {
  nlohmann::json rows = nlohmann::json::array();
  for (size_t s = 0; s < loads.size(); ++s)
    for (const WorkerLoad& l : loads[s])
      rows.push_back(
          {{"sweep", names[s]}, {key, l.worker}, {"cells", l.cells}, {"core_seconds", l.core_seconds}});
  return rows;
}

// The sweeps' cells (rank 0's; the other ranks get none), and the workers' loads: under MPI each
// rank's (`ranks`), on worker processes each process's (`worker_processes`).
std::vector<std::vector<SweepCell>> RunSweeps(const MapSweeps& plan, bool quiet, nlohmann::json& loads_json) {
  std::vector<std::vector<SweepCell>> results;
  const bool root = Root();
  const std::vector<SweepSpec>& sweeps = plan.specs;
  const std::vector<const char*>& names = plan.names;
  std::vector<std::function<void(const SweepProgress&)>> printers;
  if (root)
    for (const char* name : names) printers.push_back(Progress(name, quiet));
  std::vector<std::vector<WorkerLoad>> loads;
  try {
#ifdef GAITOPT_HAVE_MPI
    if (Distributed()) {
      // One schedule for both sweeps: Fig. 4's pieces fill the map's tail on many ranks.
      results = mpi::RunSweepsOnRanks(sweeps, printers, &loads);
      if (root) loads_json["ranks"] = LoadsJson(loads, names, "rank");
    }
#endif
    if (!Distributed() && plan.jobs > 1 && CanForkWorkers()) {
      // Worker processes, not threads: IPOPT's solves on threads take turns (map/process_sweep.h).
      results = RunSweepsOnProcesses(sweeps, printers, plan.jobs, &loads);
      loads_json["worker_processes"] = LoadsJson(loads, names, "worker");
    } else if (!Distributed()) {
      for (size_t s = 0; s < sweeps.size(); ++s) results.push_back(RunSweep(sweeps[s], printers[s]));
    }
  } catch (const std::runtime_error& e) {
    // The cells files were checked before (CheckMapFolder): a cells file that cannot be written,
    // or MPI failing. (Interrupted passes: the finished cells are on file for a resume.)
    throw EnvironmentError(e.what());
  }
  return results;
}

// The analytic side, on every rank: each cell of the grid (in the sweep's order, chain by chain),
// the boundaries on a fine list of D, and Fig. 4's curves on a fine list of V.
struct AnalyticSide {
  std::vector<std::string> cells, boundary_rows, curve_rows;
};
AnalyticSide ComputeAnalyticSide(const MapArgs& args, const MapSweeps& plan) {
  const std::vector<double>& speeds = plan.speeds;
  const std::vector<double>& steps = plan.steps;
  const std::vector<double>& curve_steps = plan.curve_steps;
  const int jobs = plan.jobs;
  AnalyticSide side;
  const size_t grid = speeds.size() * steps.size();
  side.cells = ShareWork(grid, jobs, args.stop, [&](size_t i) {
    return MapAnalyticJson(AnalyticOptimum(speeds[i % speeds.size()], steps[i / speeds.size()], args.slope))
        .dump();
  });
  std::vector<double> fine_steps;
  for (int i = 0; i < 186; ++i) fine_steps.push_back(0.05 + (1.9 - 0.05) * i / 185);
  side.boundary_rows = ShareWork(fine_steps.size(), jobs, args.stop, [&](size_t i) {
    return BoundariesRow(fine_steps[i], AnalyticBoundaries(fine_steps[i], args.slope));
  });
  constexpr int kCurveSpeeds = 381;
  side.curve_rows = ShareWork(curve_steps.size() * kCurveSpeeds, jobs, args.stop, [&](size_t k) {
    const double d = curve_steps[k / kCurveSpeeds];
    const double v_min = std::max(0.1, d / 25);
    const double v = v_min + (2.0 - v_min) * static_cast<double>(k % kCurveSpeeds) / (kCurveSpeeds - 1);
    const CollisionalGaits g = AnalyticOptimum(v, d, args.slope);
    return Num(d) + "," + Num(v) + "," + Num(g.walking.cost) + "," + (g.walking.feasible ? "true" : "false") +
           "," + Num(g.impulsive_running) + "," + Num(g.pendular_running.cost) + "," +
           Num(g.flat_walking.cost) + "\n";
  });
  return side;
}

}  // namespace

// Every check of `map`, then its sweeps; with make_folder, the output directory made (on rank 0).
MapSweeps PlanMap(const MapArgs& args, bool make_folder) {
  MapSweeps plan;
  std::tie(plan.speeds, plan.steps) = MapRanges(args.speeds, args.steps, "--speeds", "--step-lengths");
  plan.curve_steps =
      args.curve_steps.empty() ? std::vector<double>{} : ParseIncreasing("--curve-steps", args.curve_steps);
  CheckSteps(plan.curve_steps, "--curve-steps");
  // V and D are each cell's; the base problem keeps GaitProblem's, which ValidateProblem accepts.
  const ProblemArgs shared =
      ProblemArgsOf(args, {{GaitProblem{}.speed, GaitProblem{}.step_length, args.slope}});
  OwnChecks own;
  own.after_grids = [&] {
    if (args.piece_length < 0)
      throw UsageError("--piece-length = " + std::to_string(args.piece_length) +
                       ": must be >= 0 (0: whole chains)");
  };
  ProblemSetup setup = BuildProblems(shared, own);
  plan.jobs = Jobs(args.jobs);
  if (make_folder && Root()) CheckOutputDir(args.out_dir, PathIn(args, "map.csv"));

  SweepSpec spec;
  spec.speeds = plan.speeds;
  spec.steps = plan.steps;
  spec.base = setup.problems.front();
  spec.solve = setup.options;
  spec.solve.jobs = 1;  // each cell on one thread: the sweep's threads are spec.jobs
  spec.solve.starts_on_every_grid = false;
  spec.solve.stop = args.stop;
  spec.piece_length = args.piece_length;
  spec.jobs = plan.jobs;
  spec.cells_path = PathIn(args, "cells.jsonl");
  // The map's sweep, and Fig. 4's on the curves' step lengths (in a file of its own).
  plan.specs = {spec};
  plan.names = {"map"};
  if (!plan.curve_steps.empty()) {
    SweepSpec curves = spec;
    curves.steps = plan.curve_steps;
    curves.cells_path = PathIn(args, "fig4_cells.jsonl");
    plan.specs.push_back(curves);
    plan.names.push_back("fig4");
  }
  return plan;
}

void CheckMapFolder(const MapSweeps& plan, const MapFlagNames& flags) {
  for (size_t s = 0; s < plan.specs.size(); ++s) {
    const SweepSpec& spec = plan.specs[s];
    std::error_code ec;
    if (!fs::exists(spec.cells_path, ec) || fs::file_size(spec.cells_path, ec) == 0) continue;
    const nlohmann::json there = nlohmann::json::parse(FirstLine(spec.cells_path), nullptr, false);
    if (there.is_object()) {
      const nlohmann::json here = SweepHeader(spec);
      if (there != here) {
        const std::string sweep = plan.names[s];
        const auto name = [&](const std::string& key) -> std::string {
          const auto named = flags.count(sweep + "." + key) ? flags.find(sweep + "." + key) : flags.find(key);
          return named != flags.end() ? named->second : key;
        };
        throw UsageError(spec.cells_path + " holds a sweep of other options (" +
                         SweepHeaderDifferences(there, here, name) +
                         "): give those to resume it, or choose another folder");
      }
    }
    try {
      ReadSweepCells(spec);  // damaged other than in a last line cut short by a kill
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }
}

const MapFlagNames kMapFlags = {{"speeds", "--speeds"},
                                {"steps", "--step-lengths"},
                                {"fig4.steps", "--curve-steps"},
                                {"knots", "--knots"},
                                {"starts", "--starts"},
                                {"seed", "--seed"},
                                {"refine_tol", "--refine"},
                                {"max_intervals", "--max-knots"},
                                {"force_max", "--force-max"},
                                {"smoothing", "--smoothing"},
                                {"smoothing_speed", "--smoothing-speed"},
                                {"end_refinement", "--end-refinement"},
                                {"tendon_stiffness", "--tendon-stiffness"},
                                {"piece_length", "--piece-length"},
                                {"slope", "--slope"},
                                {"solver", "--solver"},
                                {"solver_options", "--ipopt-option"}};

int RunMap(const MapArgs& args, const std::string& command_line) {
  const MapSweeps plan = PlanMap(args);
  // Before any work: a folder of another sweep is bad input, and what RunSweep throws afterwards
  // is then the environment's.
  if (Root()) CheckMapFolder(plan, kMapFlags);
  nlohmann::json loads = {{"ranks", nullptr}, {"worker_processes", nullptr}};
  std::vector<std::vector<SweepCell>> results = RunSweeps(plan, args.quiet, loads);
  std::vector<SweepCell> cells, curve_cells;  // rank 0's; the other ranks have none
  if (Root()) {
    cells = std::move(results[0]);
    if (results.size() > 1) curve_cells = std::move(results[1]);
  }
  const AnalyticSide side = ComputeAnalyticSide(args, plan);
  if (!Root()) return kExitOk;  // rank 0 writes everything
  if (cells.size() != plan.speeds.size() * plan.steps.size())
    throw std::logic_error("map: the sweep returned an incomplete grid");
  std::vector<CollisionalGaits> analytic;
  for (const std::string& text : side.cells)
    analytic.push_back(MapAnalyticFromJson(nlohmann::json::parse(text)));
  const MapSummary stats = SummarizeMap(cells, analytic, 1e-3, args.slope);
  WriteOutput(PathIn(args, "map.csv"), MapCsv(cells, analytic, plan.specs.front().base));

  std::string boundaries = kBoundariesHeader;
  for (const std::string& row : side.boundary_rows) boundaries += row;
  WriteOutput(PathIn(args, "boundaries.csv"), boundaries);
  // Fig. 4: analytic cost curves on a fine speed list, and the optimiser's points.
  WriteOutput(PathIn(args, "fig4_curves.csv"), Fig4CurvesCsv(side.curve_rows));
  WriteOutput(PathIn(args, "fig4_points.csv"), Fig4PointsCsv(curve_cells));

  const nlohmann::json summary = MapSummaryFile(stats, plan, cells, curve_cells, loads, args, command_line);
  WriteOutput(PathIn(args, "summary.json"), summary.dump(1) + "\n");
  if (!args.quiet) PrintMapSummary(stats, summary["cell_errors"], args.out_dir);

  if (args.figures) {
    if (RunProgram({GAITOPT_PYTHON, FiguresScript(), "--", args.out_dir}) != 0)
      throw EnvironmentError("the figures script " + FiguresScript() +
                             " failed; it needs python3-matplotlib");
    if (!args.quiet) std::printf("     wrote %s/{fig3_map.png, fig4_costs.png}\n", args.out_dir.c_str());
  }
  // The summary is out before RunMap returns, not whenever stdio's buffer fills: a caller (Python,
  // whose own output goes through other buffers) reads it in order, on a pipe or a file as on a
  // terminal.
  std::fflush(stdout);
  return kExitOk;
}

}  // namespace gaitopt::cli
