// The command layer's private pieces, shared by its subcommands' files (not by cli/ or python/,
// which use app/commands.h). Grouped by the file that defines them.
#ifndef GAITOPT_APP_INTERNAL_H_
#define GAITOPT_APP_INTERNAL_H_

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include "analytic/collisional.h"
#include "app/commands.h"
#include "io/gait_file.h"
#include "map/map_summary.h"
#include "map/sweep.h"
#include "optimize/optimize.h"
#include "render/render.h"
#include "sim/sim.h"

namespace gaitopt::cli {

// checks.cc: the argument checks more than one subcommand makes (UsageError naming the flag).
// A number as the checks' messages and the map's files print it (%.10g).
std::string Num(double v);
std::string Num(const std::optional<double>& v);
// 15 significant digits, as the slopes' and choose's CSV files print them (the identities of S2 can
// be checked on a file to ~1e-14); empty for none.
std::string Precise(double v);
std::string Precise(const std::optional<double>& v);
// Speeds positive; steps in (0, 2).
void CheckSpeeds(const std::vector<double>& v, const char* name);
void CheckSteps(const std::vector<double>& v, const char* name);
// WriteOutput (commands.h) is defined there too.
// Creates the output directory `dir` if missing (UsageError if it cannot be) and checks that
// `probe` (a file to be written in it) can be written.
void CheckOutputDir(const std::string& dir, const std::string& probe);

// problem_args.cc: the problem and the solver's options from the flags optimize, map, slopes
// and run share, built once with every check.
// Where a problem is posed: V, D along the ground and G [rad].
struct ProblemPoint {
  double speed = 0, step = 0, slope = 0;
};
// The shared flags (the defaults of OptimizeArgs, but no point).
struct ProblemArgs {
  std::vector<ProblemPoint> points;  // a problem at each, checked on every grid of `knots`
  std::vector<int> knots = {8, 16, 32};
  int starts = 4;
  std::uint64_t seed = 1;
  double refine = 2e-5;
  int max_knots = 256;
  double force_max = 1e5, force_min = 0.0, min_stance = 1e-3;
  double smoothing = GaitProblem{}.smoothing;
  double smoothing_speed = GaitProblem{}.smoothing_speed;
  int end_refinement = 2;
  std::vector<double> work_weights = {1, 0};                          // B1, B2
  std::vector<double> swing_cost = {0};                               // c, or c, k (k = 4 where not given)
  double tendon_stiffness = std::numeric_limits<double>::infinity();  // k of a series tendon (T13)
  // D free in free_step_range ("A:B") instead of each point's step, which must then be 0.
  bool free_step = false;
  std::string free_step_range = "0.05:1.9";
  int max_evaluations = 0;
  int jobs = 0;  // checked (Jobs) and passed on as SolveOptions::jobs
  std::string solver = "auto";
  std::vector<std::string> ipopt_options;
};
// The problems (one per point, N at the finest grid) and the solver's options: the grids, starts,
// seed, evaluations, refinement, jobs and solver of ProblemArgs, every other field its default.
struct ProblemSetup {
  std::vector<GaitProblem> problems;
  SolveOptions options;
};
// A subcommand's own checks, made where that subcommand has always made them among the shared
// ones, so that of two bad flags the same one is reported.
struct OwnChecks {
  std::function<void()> after_grids;    // after --knots, --starts, --refine, --max-knots
  std::function<void()> before_solver;  // after the problems, before --max-evaluations, --jobs, --solver
};
// Checks, in this order: --knots and --starts, --refine and --max-knots, own.after_grids,
// --work-weights' and --swing-cost's counts, each problem (ValidateProblem: "--" and its message),
// own.before_solver,
// --max-evaluations, --jobs, --solver and --ipopt-option. UsageError naming the flag.
ProblemSetup BuildProblems(const ProblemArgs& args, const OwnChecks& own = {});
// The shared flags of a subcommand's arguments (OptimizeArgs, MapArgs, RunArgs, SlopesArgs) at
// `points`: every field of ProblemArgs that the struct has, by name, copied; the others keep
// ProblemArgs' defaults (the map has no work weights, run no smoothing and no jobs, ...).
template <class Args>
ProblemArgs ProblemArgsOf(const Args& args, std::vector<ProblemPoint> points);

// gait_output.cc: what the subcommands that optimise write and print about a result.
// The problem's and the solver's options, as every output file's provenance records them.
nlohmann::json OptionsJson(const GaitProblem& p, const SolveOptions& o);
// With a series tendon on level ground at a fixed step: the solve's spring-mass gait of zero muscle
// work at (V, D, k) (OptimizeResult::spring_mass) as the gait file's `spring_mass` block; null where
// none was found.
nlohmann::json SpringMassJson(const OptimizeResult& r);
// The gait file of `r` (docs/gait-file.md) with "the answer" (AnswerCost) next to the analytic
// optimum (on level ground or the slope's), and `warnings` (OptimizeWarnings).
nlohmann::json GaitJson(const OptimizeResult& r, nlohmann::json provenance,
                        const std::vector<std::string>& warnings);
// basins_output.cc: the basins of `r` (docs/gait-file.md, `basins`), the gap from the reported
// basin's answer to the next cheapest (`basin_gap`, null where there is one basin), and their lines
// in the summary.
nlohmann::json BasinsJson(const OptimizeResult& r);
nlohmann::json BasinGapJson(const OptimizeResult& r);
// The bounds the reported gait lies on (`active_bounds`): each null, or its value, the relaxed
// bound of the second solve and C's change (null where that solve did not converge).
nlohmann::json ActiveBoundsJson(const OptimizeResult& r);
void PrintBasins(const OptimizeResult& r, std::ostream& os);
// The exit status of a solve's outcome (kExit*).
int ExitStatus(SolveStatus s);
// What `optimize` prints of a result: the solve, the costs and the analytic gaits beside them.
void PrintSummary(const OptimizeResult& r, std::ostream& os);
// With the free step (app/free_step_output.cc): the D found against the analytic free step's and
// the objective's answer, printed, and as the gait file's "free_step" block.
void PrintFreeStep(const OptimizeResult& r, std::ostream& os);
nlohmann::json FreeStepJson(const OptimizeResult& r);
// Writes each warning to stderr as one line, after `what`.
void PrintWarnings(const std::vector<std::string>& warnings, const char* what);

// replay_output.cc: what the subcommands that replay write and print.
// The replay report (`simulate -o`) of `r`.
nlohmann::json ReplayJson(const sim::ReplayReport& r, const sim::ReplayOptions& o, GaitLabel gait,
                          const GaitProblem& problem, nlohmann::json provenance);
void PrintReplay(const sim::ReplayReport& r, std::ostream& os);
// Reads a gait file; a file that cannot be used is bad input (UsageError).
GaitFile ReadGait(const std::string& path);

// video.cc: what `render` and `run` share of a video.
// The video overlay's caption: the gait and "the answer" (AnswerCost) with its source.
render::Caption CaptionOf(const std::string& gait, const GaitProblem& problem, const CostAnswer& answer);
// The answer of a gait file, decided as Optimize's (AnswerFromSeries) from its grid_solutions (each
// grid's best C) and the bounds its gait lies on; from its three numbers (AnswerCost) where the
// file has no grid_solutions (older files).
CostAnswer AnswerOfGaitFile(const GaitFile& gait);
// Progress of a video on stderr: a line redrawn in place on a terminal, a plain line every 10 %
// otherwise.
std::function<void(int, int)> FrameProgress(const std::string& name);
// While one is alive, SIGPIPE is ignored: an ffmpeg that dies then makes the writes to its pipe
// fail, an error naming ffmpeg, instead of ending gaitopt without a word. (Python ignores SIGPIPE
// already, so the module's concurrent renders leave it as it was.)
class SigpipeIgnored {
 public:
  SigpipeIgnored();
  ~SigpipeIgnored();
  SigpipeIgnored(const SigpipeIgnored&) = delete;
  SigpipeIgnored& operator=(const SigpipeIgnored&) = delete;

 private:
  void (*previous_)(int);
};

// render_command.cc: EnvironmentError unless ffmpeg is on PATH.
void CheckFfmpeg();

// map_analytic.cc: the analytic side of the map and of `boundaries`.
// Boundaries on every step length, on `jobs` threads, in order.
std::vector<GaitBoundaries> Boundaries(const std::vector<double>& steps, int jobs, double slope);
extern const char* const kBoundariesHeader;
std::string BoundariesRow(double step, const GaitBoundaries& b);
// A cell's collisional gaits are analytic/'s AnalyticOptimum(speed, step, slope): the level
// map's columns, on a slope too.
// The analytic columns of one map cell as JSON and back, so that any rank can compute them.
nlohmann::json MapAnalyticJson(const CollisionalGaits& g);
CollisionalGaits MapAnalyticFromJson(const nlohmann::json& j);
// Independent items of the map's analytic side, as texts in order: spread over every rank under
// MPI, else on `jobs` threads; Interrupted before the next item where `stop` is set (threads only).
std::vector<std::string> ShareWork(size_t count, int jobs, const std::atomic<bool>* stop,
                                   const std::function<std::string(size_t)>& task);

// map_command.cc, map_output.cc: `gaitopt map`.
// The map's sweeps once its arguments are checked: the map's own and Fig. 4's on the curves'
// step lengths (when there are any), named "map" and "fig4".
struct MapSweeps {
  std::vector<double> speeds, steps, curve_steps;
  int jobs = 1;
  std::vector<SweepSpec> specs;
  std::vector<const char*> names;
};
// Every check of `map` (UsageError naming the flag), then its sweeps; with make_folder, the
// output directory is made (on MPI rank 0), else nothing is written.
MapSweeps PlanMap(const MapArgs& args, bool make_folder = true);
// The flag that sets each option a sweep's cells file records, by its key there ("fig4.steps":
// Fig. 4's sweep's "steps"); options not in it are named by their keys.
using MapFlagNames = std::map<std::string, std::string>;
extern const MapFlagNames kMapFlags;  // map's own flags
// Refuses (UsageError) a cells file in the map's folder that holds a sweep of other options,
// naming each option that differs by `flags` with its value there and here, or that is damaged
// (other than in a last line cut short by a kill, which it cuts as a resume would). Writes nothing
// else.
void CheckMapFolder(const MapSweeps& plan, const MapFlagNames& flags);
// map.csv of the sweep's cells and their analytic columns, in the same order, and each cell's swing
// cost by base's c and k (the same for every gait of the cell: it changes no other column).
std::string MapCsv(const std::vector<SweepCell>& cells, const std::vector<CollisionalGaits>& analytic,
                   const GaitProblem& base);
// Fig. 4's analytic curves (rows made by the analytic side) and the optimiser's points.
std::string Fig4CurvesCsv(const std::vector<std::string>& curve_rows);
std::string Fig4PointsCsv(const std::vector<SweepCell>& curve_cells);
// summary.json: the statistics, the cells whose solver threw, the workers' loads (`loads`, keys
// "ranks" and "worker_processes" as RunSweeps fills them) and the provenance.
nlohmann::json MapSummaryFile(const MapSummary& stats, const MapSweeps& sweeps,
                              const std::vector<SweepCell>& cells, const std::vector<SweepCell>& curve_cells,
                              const nlohmann::json& loads, const MapArgs& args,
                              const std::string& command_line);
// The lines `map` prints about the statistics and the files written in `out_dir`.
void PrintMapSummary(const MapSummary& stats, const nlohmann::json& cell_errors, const std::string& out_dir);

// run_report.cc: DIR/report.md of `run`.
// One of run's canonical gaits, and what became of it.
struct RunGait {
  std::string name;
  double speed, step, slope;
};
std::string RunReport(const RunArgs& args, const std::string& command_line, const SolveOptions& options,
                      const std::vector<RunGait>& gaits, const std::vector<OptimizeResult>& results,
                      const std::vector<std::optional<sim::ReplayReport>>& replays,
                      const nlohmann::json& map_summary);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_INTERNAL_H_
