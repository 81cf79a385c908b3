// The gait map: analytic collisional gaits and boundaries, the optimiser's sweep, and the figures.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <limits>
#include <sstream>
#include <thread>
#include <utility>

#include "app/commands.h"
#include "app/parallel.h"
#include "app/progress.h"
#include "app/provenance.h"
#include "app/ranges.h"
#include "app/resources.h"
#include "app/solver.h"
#include "app/subprocess.h"
#include "io/gait_file.h"
#include "map/map_summary.h"
#include "analytic/collisional.h"
#include "optimize/optimize.h"
#include "map/sweep.h"
#ifdef GAITOPT_HAVE_MPI
#include "map/mpi/mpi_sweep.h"
#endif

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

std::string Num(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}
std::string Num(const std::optional<double>& v) {
  return v ? Num(*v) : "";
}

void CheckSpeeds(const std::vector<double>& v, const char* name) {
  for (double x : v) {
    if (!(x > 0)) throw UsageError(std::string(name) + ": speed " + Num(x) + " must be positive");
  }
}
void CheckSteps(const std::vector<double>& v, const char* name) {
  for (double x : v) {
    if (!(x > 0 && x < 2)) throw UsageError(std::string(name) + ": step " + Num(x) + " must lie in (0, 2)");
  }
}

nlohmann::json CollisionalJson(const CollisionalGaits& g) {
  const PendularRun& p = g.pendular_running;
  return {{"walking",
           {{"cost", g.walking.cost},
            {"feasible", g.walking.feasible},
            {"pushoff_speed", g.walking.pushoff_speed},
            {"angle", g.walking.half_angle}}},
          {"impulsive_running", {{"cost", g.impulsive_running}, {"feasible", true}}},
          {"pendular_running",
           {{"cost", p.cost},
            {"feasible", p.feasible},
            {"angle", p.angle},
            {"flight_fraction", p.flight_fraction},
            {"arc_speed", p.arc_speed},
            {"pushoff_impulse", p.pushoff_impulse}}},
          {"flat_walking",
           {{"cost", g.flat_walking.cost},
            {"feasible", g.flat_walking.feasible},
            {"height", g.flat_walking.height}}},
          {"optimal", GaitLabelName(g.optimal)}};
}

// The collisional gaits on a slope (docs/collisional.md, S3-S18) as JSON: walking, pendular and
// impulsive running with both works, passive walking, the optimum and the lower bound of S2b.
nlohmann::json SlopeCollisionalJson(double speed, double step, double slope) {
  const SlopeCollisionalGaits gaits = CollisionalOnSlope(speed, step, slope);
  nlohmann::json walking = nullptr, pendular = nullptr;
  if (gaits.walking) {
    const SlopeWalk& w = *gaits.walking;
    walking = {{"cost", w.cost},
               {"cost_negative", -w.negative_work / step},
               {"positive_work", w.positive_work},
               {"negative_work", w.negative_work},
               {"pushoff_impulse", w.pushoff_impulse},
               {"heelstrike_impulse", w.heelstrike_impulse},
               {"heelstrike_speed", w.heelstrike_speed},
               {"pushoff_speed", w.pushoff_speed},
               {"least_leg_force", w.least_leg_force},
               {"arc_passes_top", w.arc_passes_top},
               {"angle", w.half_angle},
               {"feasible", w.feasible}};
  }
  if (gaits.pendular_running) {
    const SlopePendularRun& m = *gaits.pendular_running;
    pendular = {{"cost", m.cost},
                {"cost_negative", -m.negative_work / step},
                {"positive_work", m.positive_work},
                {"negative_work", m.negative_work},
                {"heelstrike_angle", m.heelstrike_angle},
                {"pushoff_angle", m.pushoff_angle},
                {"flight_fraction", m.flight_fraction},
                {"pushoff_impulse", m.pushoff_impulse},
                {"heelstrike_impulse", m.heelstrike_impulse},
                {"arc_entry_speed", m.arc_entry_speed},
                {"arc_exit_speed", m.arc_exit_speed},
                {"feasible", m.feasible},
                {"complete", m.complete}};  // false: the cost is only an upper bound (S16)
  }
  const SlopeRun& r = gaits.impulsive_running;
  const PassiveWalk& p = gaits.passive_walking;
  return {{"speed", speed},
          {"step", step},
          {"slope", slope},
          {"walking", walking},
          {"impulsive_running",
           {{"cost", r.cost},
            {"cost_negative", -r.negative_work / step},
            {"positive_work", r.positive_work},
            {"negative_work", r.negative_work},
            {"feasible", true}}},
          {"passive_walking",
           {{"exists", p.exists},
            {"speed", p.speed ? nlohmann::json(*p.speed) : nlohmann::json()},
            {"heelstrike_speed", p.heelstrike_speed},
            {"pushoff_speed", p.pushoff_speed}}},
          {"lower_bound", std::max(0.0, std::sin(slope))},
          {"pendular_running", pendular},
          {"flat_walking", nullptr},
          {"optimal", GaitLabelName(gaits.optimal)},
          {"optimal_cost", gaits.optimal_cost}};
}

// The slope's collisional gaits in the level map's columns: the walk's cost and feasibility, the
// bounce's, the pendular optimum's cost and mean angle (alpha + beta)/2; flat walking is not
// derived on a slope (NaN). The optimum is CollisionalOnSlope's, flagged where it is the lower
// bound (its label then undetermined) or only an upper bound.
CollisionalGaits MapAnalytic(double speed, double step, double slope) {
  if (slope == 0) return Collisional(speed, step);
  const SlopeCollisionalGaits s = CollisionalOnSlope(speed, step, slope);
  const double nan = std::numeric_limits<double>::quiet_NaN();
  CollisionalGaits g;
  g.walking.cost = s.walking ? s.walking->cost : nan;
  g.walking.feasible = s.walking && s.walking->feasible;
  g.walking.half_angle = std::asin(0.5 * step);
  g.impulsive_running = s.impulsive_running.cost;
  g.pendular_running.cost = s.pendular_running ? s.pendular_running->cost : nan;
  g.pendular_running.angle =
      s.pendular_running ? 0.5 * (s.pendular_running->heelstrike_angle + s.pendular_running->pushoff_angle)
                         : nan;
  g.pendular_running.feasible = s.pendular_running.has_value();
  g.flat_walking.cost = nan;
  g.flat_walking.feasible = false;
  g.optimal = s.optimal;
  g.optimal_cost = s.optimal_cost;
  g.optimum_at_lower_bound =
      s.optimal_cost - std::max(0.0, std::sin(slope)) <= 1e-9 * CostErrorScale(s.optimal_cost, slope);
  g.optimum_is_upper_bound = s.pendular_running && !s.pendular_running->complete;
  return g;
}

// Boundaries on every step length, in parallel, in order.
std::vector<GaitBoundaries> Boundaries(const std::vector<double>& steps, int jobs, double slope) {
  std::vector<GaitBoundaries> out(steps.size());
  ParallelFor(steps.size(), jobs, [&](size_t i) { out[i] = AnalyticBoundaries(steps[i], slope); });
  return out;
}

constexpr const char* kBoundariesHeader = "step,walk_to_pendular,pendular_to_impulsive,walk_feasibility\n";
std::string BoundariesRow(double step, const GaitBoundaries& b) {
  return Num(step) + "," + Num(b.walk_to_pendular) + "," + Num(b.pendular_to_impulsive) + "," +
         Num(b.walk_feasibility) + "\n";
}
std::string BoundariesCsv(const std::vector<double>& steps, const std::vector<GaitBoundaries>& b) {
  std::string csv = kBoundariesHeader;
  for (size_t i = 0; i < steps.size(); ++i) csv += BoundariesRow(steps[i], b[i]);
  return csv;
}

// The analytic columns of one map cell (all that map.csv and SummarizeMap read) as JSON and back,
// so that any rank can compute them; NaN (a gait a slope does not have) travels as null.
nlohmann::json MapAnalyticJson(const CollisionalGaits& g) {
  const auto number = [](double x) { return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x); };
  return {number(g.walking.cost),           g.walking.feasible,
          number(g.impulsive_running),      number(g.pendular_running.cost),
          number(g.pendular_running.angle), number(g.flat_walking.cost),
          GaitLabelName(g.optimal),         number(g.optimal_cost),
          g.optimum_at_lower_bound,         g.optimum_is_upper_bound};
}
CollisionalGaits MapAnalyticFromJson(const nlohmann::json& j) {
  const auto number = [&](int k) {
    return j[k].is_null() ? std::numeric_limits<double>::quiet_NaN() : j[k].get<double>();
  };
  CollisionalGaits g;
  g.walking.cost = number(0);
  g.walking.feasible = j[1].get<bool>();
  g.impulsive_running = number(2);
  g.pendular_running.cost = number(3);
  g.pendular_running.angle = number(4);
  g.flat_walking.cost = number(5);
  g.optimal = ParseGaitLabel(j[6].get<std::string>()).value_or(GaitLabel::kOther);
  g.optimal_cost = number(7);
  g.optimum_at_lower_bound = j[8].get<bool>();
  g.optimum_is_upper_bound = j[9].get<bool>();
  return g;
}

// Independent items of the map's analytic side, as texts in order: spread over every rank under
// MPI (the solving ranks would idle otherwise), else on `jobs` threads. Results are the same
// either way. Where `stop` is set (MapArgs::stop; threads only), Interrupted before the next item:
// the boundaries alone take seconds.
std::vector<std::string> ShareWork(size_t count, int jobs, const std::atomic<bool>* stop,
                                   const std::function<std::string(size_t)>& task) {
#ifdef GAITOPT_HAVE_MPI
  if (mpi::Size() > 1)
    return mpi::ShareOnRanks(static_cast<int>(count), jobs, [&](int k) { return task(k); });
#endif
  std::vector<std::string> out(count);
  ParallelFor(count, jobs, [&](size_t i) {
    if (StopRequested(stop)) throw Interrupted();
    out[i] = task(i);
  });
  return out;
}

// The figures script gaitopt ships.
std::string FiguresScript() {
  return DataPath("scripts/figures.py");
}

}  // namespace

std::pair<std::vector<double>, std::vector<double>> MapRanges(const std::string& speeds_text,
                                                              const std::string& steps_text,
                                                              const char* speeds_name,
                                                              const char* steps_name) {
  std::vector<double> speeds = ParseValues(speeds_name, speeds_text);
  std::vector<double> steps = ParseValues(steps_name, steps_text);
  CheckSpeeds(speeds, speeds_name);
  CheckSteps(steps, steps_name);
  // The closed-form walk's arc time needs V above about D/30 (docs/collisional.md); D/25 keeps a
  // margin for the cells' comparison.
  for (double v : speeds) {
    for (double d : steps) {
      if (v < d / 25)
        throw UsageError(std::string(speeds_name) + ": V = " + Num(v) + " is below D/25 for D = " + Num(d));
    }
  }
  return {std::move(speeds), std::move(steps)};
}

int Jobs(int requested) {
  if (requested < 0 || requested > kMaxJobs)
    throw UsageError("--jobs = " + std::to_string(requested) + ": must lie in 0.." +
                     std::to_string(kMaxJobs) + " (0: all cores)");
  return requested > 0 ? requested : std::max(1u, std::thread::hardware_concurrency());
}

nlohmann::json CollisionalReport(const CollisionalArgs& args) {
  if (!(std::isfinite(args.speed) && args.speed > 0))
    throw UsageError("--speed = " + Num(args.speed) + ": must be finite and positive");
  if (!(args.step > 0 && args.step < 2))
    throw UsageError("--step = " + Num(args.step) + ": must lie in (0, 2)");
  if (args.speed < args.step / 25) throw UsageError("--speed: the arc-time solution needs V > D/25");
  // Beyond it the arc's top speed squared overflows the solve's range and the costs come out null.
  if (args.speed > 1e3)
    throw UsageError("--speed = " + Num(args.speed) + ": the arc-time solution needs V <= 1000");
  if (!(std::isfinite(args.slope) && std::abs(args.slope) < 0.5))
    throw UsageError("--slope = " + Num(args.slope) + ": must lie in (-0.5, 0.5) radians");
  if (args.slope != 0) return SlopeCollisionalJson(args.speed, args.step, args.slope);
  nlohmann::json j = CollisionalJson(Collisional(args.speed, args.step));
  j["speed"] = args.speed;
  j["step"] = args.step;
  j["slope"] = 0.0;
  j["passive_walking"] = {{"exists", false}, {"speed", nullptr}};
  return j;
}

int RunCollisional(const CollisionalArgs& args) {
  std::cout << CollisionalReport(args).dump(2) << "\n";
  return kExitOk;
}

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
    WriteFileAtomically(args.output, csv);
  }
  return kExitOk;
}

int RunMap(const MapArgs& args, const std::string& command_line) {
  const auto [speeds, steps] = MapRanges(args.speeds, args.steps, "--speeds", "--step-lengths");
  const std::vector<double> curve_steps =
      args.curve_steps.empty() ? std::vector<double>{} : ParseValues("--curve-steps", args.curve_steps);
  CheckSteps(curve_steps, "--curve-steps");
  CheckSolveArgs(args.knots, args.starts);
  CheckRefineArgs(args.refine, args.max_knots);
  if (args.piece_length < 0)
    throw UsageError("--piece-length = " + std::to_string(args.piece_length) +
                     ": must be >= 0 (0: whole chains)");
  GaitProblem base;
  base.smoothing = args.smoothing;
  base.smoothing_speed = args.smoothing_speed;
  base.end_refinement = args.end_refinement;
  base.slope = args.slope;
  try {
    for (const int n : args.knots) {
      base.intervals = n;
      ValidateProblem(base);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--") + e.what());
  }
  const int jobs = Jobs(args.jobs);
  SolveOptions solver;
  SetSolver(args.solver, args.ipopt_options, solver);
  // Under mpirun every rank solves and rank 0 alone schedules and writes (mpi/mpi_sweep.h).
#ifdef GAITOPT_HAVE_MPI
  const bool distributed = mpi::Size() > 1;
  const bool root = mpi::Rank() == 0;
#else
  [[maybe_unused]] const bool distributed = false;
  const bool root = true;
#endif
  std::error_code ec;
  if (root) {
    fs::create_directories(args.out_dir, ec);
    if (ec || !fs::is_directory(args.out_dir))
      throw UsageError(args.out_dir + ": cannot create output directory");
    CheckWritable((fs::path(args.out_dir) / "map.csv").string());
  }
  const auto path = [&](const char* name) { return (fs::path(args.out_dir) / name).string(); };

  SweepSpec spec;
  spec.speeds = speeds;
  spec.steps = steps;
  spec.base = base;
  spec.solve.intervals = args.knots;
  spec.solve.starts = args.starts;
  spec.solve.seed = args.seed;
  spec.solve.starts_on_every_grid = false;
  spec.solve.refine_tol = args.refine;
  spec.solve.max_intervals = args.max_knots;
  spec.solve.solver = solver.solver;
  spec.solve.stop = args.stop;
  spec.piece_length = args.piece_length;
  spec.jobs = jobs;
  spec.cells_path = path("cells.jsonl");
  // The map's sweep, and Fig. 4's on the curves' step lengths (in a file of its own).
  std::vector<SweepSpec> sweeps = {spec};
  std::vector<const char*> names = {"map"};
  if (!curve_steps.empty()) {
    SweepSpec curves = spec;
    curves.steps = curve_steps;
    curves.cells_path = path("fig4_cells.jsonl");
    sweeps.push_back(curves);
    names.push_back("fig4");
  }
  std::vector<std::vector<SweepCell>> results;
  nlohmann::json rank_loads = nullptr;
  try {
#ifdef GAITOPT_HAVE_MPI
    if (distributed) {
      // One schedule for both sweeps: Fig. 4's pieces fill the map's tail on many ranks.
      std::vector<std::function<void(const SweepProgress&)>> printers;
      if (root)
        for (const char* name : names) printers.emplace_back(ProgressPrinter(name));
      std::vector<std::vector<mpi::RankLoad>> loads;
      results = mpi::RunSweepsOnRanks(sweeps, printers, &loads);
      if (root) {
        rank_loads = nlohmann::json::array();
        for (size_t s = 0; s < loads.size(); ++s)
          for (const mpi::RankLoad& l : loads[s])
            rank_loads.push_back({{"sweep", names[s]},
                                  {"rank", l.rank},
                                  {"cells", l.cells},
                                  {"core_seconds", l.core_seconds}});
      }
    }
#endif
    if (!distributed)
      for (size_t s = 0; s < sweeps.size(); ++s)
        results.push_back(RunSweep(sweeps[s], ProgressPrinter(names[s])));
  } catch (const Interrupted&) {
    throw;  // not bad input: the finished cells are on file for a resume
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  std::vector<SweepCell> cells, curve_cells;  // rank 0's; the other ranks have none
  if (root) {
    cells = std::move(results[0]);
    if (results.size() > 1) curve_cells = std::move(results[1]);
  }
  // The analytic side, on every rank: each cell of the grid (in the sweep's order, chain by chain),
  // the boundaries on a fine list of D, and Fig. 4's curves on a fine list of V.
  const size_t grid = speeds.size() * steps.size();
  const std::vector<std::string> analytic_text = ShareWork(grid, jobs, args.stop, [&](size_t i) {
    return MapAnalyticJson(MapAnalytic(speeds[i % speeds.size()], steps[i / speeds.size()], args.slope))
        .dump();
  });
  std::vector<double> fine_steps;
  for (int i = 0; i < 186; ++i) fine_steps.push_back(0.05 + (1.9 - 0.05) * i / 185);
  const std::vector<std::string> boundary_rows = ShareWork(fine_steps.size(), jobs, args.stop, [&](size_t i) {
    return BoundariesRow(fine_steps[i], AnalyticBoundaries(fine_steps[i], args.slope));
  });
  constexpr int kCurveSpeeds = 381;
  const std::vector<std::string> curve_rows =
      ShareWork(curve_steps.size() * kCurveSpeeds, jobs, args.stop, [&](size_t k) {
        const double d = curve_steps[k / kCurveSpeeds];
        const double v_min = std::max(0.1, d / 25);
        const double v = v_min + (2.0 - v_min) * static_cast<double>(k % kCurveSpeeds) / (kCurveSpeeds - 1);
        const CollisionalGaits g = MapAnalytic(v, d, args.slope);
        return Num(d) + "," + Num(v) + "," + Num(g.walking.cost) + "," +
               (g.walking.feasible ? "true" : "false") + "," + Num(g.impulsive_running) + "," +
               Num(g.pendular_running.cost) + "," + Num(g.flat_walking.cost) + "\n";
      });
  if (!root) return kExitOk;  // rank 0 writes everything
  if (cells.size() != grid) throw std::logic_error("map: the sweep returned an incomplete grid");
  std::vector<CollisionalGaits> analytic;
  for (const std::string& text : analytic_text)
    analytic.push_back(MapAnalyticFromJson(nlohmann::json::parse(text)));
  std::ostringstream csv;
  csv << "speed,step,gait,cost,cost_extrapolated,cost_extrapolated_quadratic,walking_cost,walking_feasible,"
         "impulsive_running_cost,pendular_running_cost,pendular_running_angle,flat_walking_cost,analytic_"
         "cost,"
         "analytic_label,status,max_violation,iterations,seconds,observed_order,knots,analytic_at_lower_"
         "bound,"
         "analytic_upper_bound_only\n";
  for (size_t k = 0; k < cells.size(); ++k) {
    const SweepCell& c = cells[k];
    const CollisionalGaits& a = analytic[k];
    const bool ok = c.status == SolveStatus::kConverged;
    csv << Num(c.speed) << "," << Num(c.step) << "," << (ok ? GaitLabelName(c.gait) : "") << ","
        << (ok ? Num(c.cost) : "") << "," << Num(ok ? c.cost_extrapolated : std::nullopt) << ","
        << Num(ok ? c.cost_extrapolated_quadratic : std::nullopt) << "," << Num(a.walking.cost) << ","
        << (a.walking.feasible ? "true" : "false") << "," << Num(a.impulsive_running) << ","
        << Num(a.pendular_running.cost) << "," << Num(a.pendular_running.angle) << ","
        << Num(a.flat_walking.cost) << "," << Num(a.optimal_cost) << "," << GaitLabelName(a.optimal) << ","
        << SolveStatusName(c.status) << "," << Num(c.max_violation) << "," << c.iterations << ","
        << Num(c.seconds) << "," << Num(ok ? c.observed_order : std::nullopt) << ",";
    for (size_t g = 0; g < c.knots.size(); ++g) csv << (g ? " " : "") << c.knots[g];
    csv << "," << (a.optimum_at_lower_bound ? "true" : "false") << ","
        << (a.optimum_is_upper_bound ? "true" : "false") << "\n";
  }
  const MapSummary stats = SummarizeMap(cells, analytic, 1e-3, args.slope);
  WriteFileAtomically(path("map.csv"), csv.str());

  std::string boundaries = kBoundariesHeader;
  for (const std::string& row : boundary_rows) boundaries += row;
  WriteFileAtomically(path("boundaries.csv"), boundaries);

  // Fig. 4: analytic cost curves on a fine speed list, and the optimiser's points.
  std::ostringstream curves, points;
  curves << "step,speed,walking,walking_feasible,impulsive_running,pendular_running,flat_walking\n";
  for (const std::string& row : curve_rows) curves << row;
  points << "step,speed,gait,cost,cost_extrapolated,cost_extrapolated_quadratic,status\n";
  for (const SweepCell& c : curve_cells) {
    const bool ok = c.status == SolveStatus::kConverged;
    points << Num(c.step) << "," << Num(c.speed) << "," << (ok ? GaitLabelName(c.gait) : "") << ","
           << (ok ? Num(c.cost) : "") << "," << Num(ok ? c.cost_extrapolated : std::nullopt) << ","
           << Num(ok ? c.cost_extrapolated_quadratic : std::nullopt) << "," << SolveStatusName(c.status)
           << "\n";
  }
  WriteFileAtomically(path("fig4_curves.csv"), curves.str());
  WriteFileAtomically(path("fig4_points.csv"), points.str());

  nlohmann::json summary = MapSummaryJson(stats);
  // Cells whose solver threw (SolveCell): failed, with the reason, and the sweep went on.
  nlohmann::json cell_errors = nlohmann::json::array();
  for (const std::vector<SweepCell>* list : {&cells, &curve_cells})
    for (const SweepCell& c : *list)
      if (!c.error.empty())
        cell_errors.push_back({{"sweep", list == &cells ? "map" : "fig4"},
                               {"speed", c.speed},
                               {"step", c.step},
                               {"error", c.error}});
  summary["cell_errors"] = cell_errors;
  // Under MPI: each rank's share of the cells solved in this run, and their solves' core-seconds.
  summary["ranks"] = rank_loads;
  summary["provenance"] = MakeProvenance(command_line, {{"speeds", speeds},
                                                        {"steps", steps},
                                                        {"curve_steps", curve_steps},
                                                        {"knots", args.knots},
                                                        {"refine", args.refine},
                                                        {"max_knots", args.max_knots},
                                                        {"starts", args.starts},
                                                        {"seed", args.seed},
                                                        {"smoothing", args.smoothing},
                                                        {"smoothing_speed", args.smoothing_speed},
                                                        {"end_refinement", args.end_refinement},
                                                        {"slope", args.slope},
                                                        {"piece_length", args.piece_length},
                                                        {"solver", args.solver}});
  WriteFileAtomically(path("summary.json"), summary.dump(1) + "\n");
  std::printf(
      "map: %d cells, %d converged; labels agree with the analytic map on %.1f%% (%d disagreements, %d "
      "not next to a boundary)\n",
      stats.cells, stats.converged, 100.0 * stats.label_agreement,
      static_cast<int>(stats.disagreements.size()), stats.disagreements_not_next_to_boundary);
  if (stats.labels_undetermined > 0) {
    std::printf(
        "     %d cells without a determined label: %d where the optimum is the lower bound max(0, sin G) "
        "(C_inf within %.0e of it on %d of %d converged), %d where the analytic optimum is "
        "only an upper bound\n",
        stats.labels_undetermined, stats.at_lower_bound, stats.cost_tolerance, stats.at_lower_bound_within,
        stats.at_lower_bound_converged, stats.upper_bound_only);
  }
  if (stats.cost_cells_compared == 0) {
    std::printf("     extrapolated costs not compared: that needs three grids in --knots\n");
  } else {
    std::printf(
        "     quadratic C_inf within %.0e of the analytic optimum on %d of %d walking/pendular cells "
        "(1e-4: %d; median %.1e); worst %.2g (linear), %.2g (quadratic, at V = %.3g, D = %.3g)\n",
        stats.cost_tolerance, stats.within, stats.cost_cells_compared, stats.within_1e4,
        *stats.median_quadratic, stats.worst_linear, stats.worst_quadratic, *stats.worst_quadratic_speed,
        *stats.worst_quadratic_step);
  }
  if (!cell_errors.empty()) {
    std::printf("     %zu cells failed because the solver threw, the first at V = %.3g, D = %.3g: %s\n",
                cell_errors.size(), cell_errors[0]["speed"].get<double>(),
                cell_errors[0]["step"].get<double>(), cell_errors[0]["error"].get<std::string>().c_str());
  }
  std::printf("     wrote %s/{map.csv, boundaries.csv, fig4_curves.csv, fig4_points.csv, summary.json}\n",
              args.out_dir.c_str());

  if (args.figures) {
    if (RunProgram({GAITOPT_PYTHON, FiguresScript(), "--", args.out_dir}) != 0) {
      std::cerr << "gaitopt: error: the figures script " << FiguresScript()
                << " failed; it needs python3-matplotlib\n";
      return kExitInternal;
    }
    std::printf("     wrote %s/{fig3_map.png, fig4_costs.png}\n", args.out_dir.c_str());
  }
  return kExitOk;
}

}  // namespace gaitopt::cli
