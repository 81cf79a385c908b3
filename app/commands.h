// The command layer of gaitopt: every subcommand, from its argument struct to the files it writes
// and the lines it prints, shared by the gaitopt executable (cli/main.cc) and the Python extension
// module (python/gaitopt_module.cc). No physics here: that is in the libraries below.
//
// What it offers: per subcommand an argument struct (*Args, the CLI's defaults) and Run*(args),
// which checks them, does the work and returns the process exit status (kExit*); and, for the
// Python module, the pieces of some Run* that return values instead of printing (OptimizeSetup,
// OptimizeGaitJson, SimulateGait, RenderGait, CollisionalReport, BoundariesTable). Bad input
// throws UsageError (one line naming the flag) before any file is written.
//
// Who owns what: the caller owns the argument structs; a Run* owns what it writes (the files it
// names, and stdout/stderr for its report and progress). The `stop` pointers are borrowed and
// must outlive the call. Each subcommand's code is in app/<name>_command.cc; what several share
// (checks, the problem from the flags, the gait and replay output) is declared in app/internal.h,
// private to this folder.
//
// Thread safety: the functions keep no state between calls, but Run* print to stdout and stderr
// and write files, so run one at a time per output directory; the value-returning pieces may run
// side by side. The `stop` flags may be set from any thread.
#ifndef GAITOPT_APP_COMMANDS_H_
#define GAITOPT_APP_COMMANDS_H_

#include <atomic>
#include <cstdint>
#include <limits>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>
#include <vector>

#include "analytic/collisional.h"
#include "io/gait_file.h"
#include "optimize/optimize.h"
#include "sim/sim.h"

namespace gaitopt::cli {

// Exit statuses, stable for scripts.
constexpr int kExitOk = 0;
constexpr int kExitInternal = 1;       // an unexpected error inside gaitopt
constexpr int kExitEnvironment = 1;    // the environment failed: see EnvironmentError
constexpr int kExitUsage = 2;          // bad input: flags, values, files; nothing was written
constexpr int kExitInfeasible = 3;     // the solver ended at a point violating the constraints
constexpr int kExitFailed = 4;         // the solver failed or did not terminate
constexpr int kExitInterrupted = 130;  // stopped (Interrupted, util/interrupt.h): 128 + SIGINT

// Bad input (a flag, a value, a file the user named): one line naming it, exit status kExitUsage.
// Thrown before anything is written.
struct UsageError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// A failure of the environment, not of the input: a program gaitopt runs is missing or fails
// (ffmpeg, the figure scripts' Python), a file cannot be written though its folder was checked
// (a full disk, a folder removed or made read-only meanwhile), or gaitopt's own data is missing.
// One line naming what failed, exit status kExitEnvironment.
struct EnvironmentError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

// Refuses an output path whose directory is missing or not writable, before any work is done.
void CheckWritable(const std::string& path);
// Writes `text` to `path` through a temporary file and a rename (WriteFileAtomically): after
// CheckWritable, a failure is the environment's (EnvironmentError naming the path).
void WriteOutput(const std::string& path, const std::string& text);
// Refuses grid sizes below 2 (or absurdly large), a list that repeats a grid or is not increasing,
// and fewer than one start.
void CheckSolveArgs(const std::vector<int>& knots, int starts);
// Refuses a refinement tolerance outside [0, 1), a finest grid outside [2, 4096], and, with
// refinement asked for, a finest grid (--max-knots) below the finest of `knots`.
void CheckRefineArgs(double refine, int max_knots, const std::vector<int>& knots);
// Refuses a thread count outside [0, kMaxJobs] (0: all cores); returns the count to use.
constexpr int kMaxJobs = 1024;
int Jobs(int requested);
// Parses and checks a map's speed and step-length ranges (named as the flags that gave them):
// speeds positive and finite, steps in (0, 2), every V at least D/25.
std::pair<std::vector<double>, std::vector<double>> MapRanges(const std::string& speeds_text,
                                                              const std::string& steps_text,
                                                              const char* speeds_name,
                                                              const char* steps_name);

struct OptimizeArgs {
  double speed = 0;
  double step = std::numeric_limits<double>::quiet_NaN();  // NaN: not given (required unless free_step)
  std::vector<int> knots = {8, 16, 32};
  int starts = 4;
  std::uint64_t seed = 1;
  // F_max high enough to be an unused constraint, as the paper keeps it (Methods): a bounce's
  // impulse over the stance epsilon needs ~10/epsilon; the answer reports it where it is active.
  double force_max = 1e5;
  double force_min = 0.0;
  double min_stance = 1e-3;
  double smoothing = GaitProblem{}.smoothing;              // c of (T4), docs/transcription.md
  double smoothing_speed = GaitProblem{}.smoothing_speed;  // V_s of (T4); 0: no speed factor
  int end_refinement = 2;                                  // m of (T11); 0: the paper's even grid
  double slope = 0;                                        // G [rad], positive uphill
  std::vector<double> work_weights = {1, 0};               // B1, B2 of C_w (S2c)
  std::vector<double> swing_cost = {0};                    // c[, k] of C_swing (docs/swing-cost.md)
  double tendon_stiffness =
      std::numeric_limits<double>::infinity();  // k of a series tendon; inf: rigid (T13)
  // --free-step [A:B]: D a decision variable in A:B instead of `step` (docs/swing-cost.md).
  bool free_step = false;
  std::string free_step_range = "0.05:1.9";
  int max_evaluations = 0;                 // per solve; 0: 300 + 40 N
  double refine = 2e-5;                    // SolveOptions::refine_tol
  int max_knots = 256;                     // SolveOptions::max_intervals
  int jobs = 0;                            // SolveOptions::jobs; 0: all cores
  std::string solver = "auto";             // SetSolver (app/solver.h)
  std::vector<std::string> ipopt_options;  // NAME=VALUE, with --solver ipopt
  std::string output;                      // empty: no file
  bool quiet = false;
  bool simulate = false;  // replay the result in MuJoCo straight away
  std::string report;     // with simulate: write the replay report here
};
int RunOptimize(const OptimizeArgs& args, const std::string& command_line);

// The problem and the solver's options `optimize` solves, after every check of RunOptimize
// (UsageError naming the flag).
std::pair<GaitProblem, SolveOptions> OptimizeSetup(const OptimizeArgs& args);
// The gait file `optimize -o` writes of `result` (docs/gait-file.md), its provenance naming
// `command_line`. Of a solve that did not converge too, though the CLI writes none of it.
nlohmann::json OptimizeGaitJson(const OptimizeResult& result, const std::string& command_line);

struct SimulateArgs {
  std::string gait_file;
  int steps = 1;
  double timestep = 1e-3;
  std::string model;   // empty: the shipped models/point_mass_leg.xml
  std::string output;  // empty: no report file
  // Set from another thread to abandon the replay (sim::ReplayOptions::stop). Null: never stopped.
  const std::atomic<bool>* stop = nullptr;
};
int RunSimulate(const SimulateArgs& args, const std::string& command_line);

// Replays `gait` in MuJoCo as `simulate` does, after its checks of `args` (UsageError): the replay
// report `simulate -o` writes (without its `gait_file`), and the report itself in `report`.
nlohmann::json SimulateGait(const SimulateArgs& args, const GaitFile& gait, const std::string& command_line,
                            sim::ReplayReport* report = nullptr);
// The shipped MJCF model where `path` is empty, else `path`; UsageError if MuJoCo refuses the
// model at `path`, EnvironmentError if it refuses the shipped one (an installation without it).
std::unique_ptr<sim::Model> LoadModel(const std::string& path);

struct RenderArgs {
  std::string gait_file;
  std::string output;  // MP4
  std::string still;   // PNG, optional
  int steps = 3;
  int width = 640, height = 480;
  int fps = 30;
  double slowmo = 0;  // video seconds per time unit; 0: per gait (render::DefaultSlowmo)
  std::string camera = "follow";
  std::string model;
  // Set from another thread to abandon the video: RenderGait then throws Interrupted before the
  // next frame and leaves no file (render::VideoOptions::stop). Null: never stopped.
  const std::atomic<bool>* stop = nullptr;
};
int RunRender(const RenderArgs& args);
// Renders `gait` as `render` does, after its checks of `args` (UsageError; ffmpeg missing:
// EnvironmentError); returns the line `render` prints about what it wrote. Once the checks
// pass, a failure (ffmpeg failing, the disk) is an EnvironmentError and leaves no file.
std::string RenderGait(const RenderArgs& args, const GaitFile& gait);

struct CollisionalArgs {
  double speed = 0;
  double step = 0;                       // 0 (not given) with free_step
  double slope = 0;                      // G [rad], positive uphill
  std::vector<double> swing_cost = {0};  // c[, k] of C_swing (docs/swing-cost.md)
  // The free step (FreeStepCollisional) over the range A:B instead of one D; where the flag is given
  // without a range, the default.
  bool free_step = false;
  std::string free_step_range = "0.05:1.9";
};
int RunCollisional(const CollisionalArgs& args);
// What `collisional` prints: every collisional gait's cost at (V, D, G) (docs/collisional.md), each
// with the swing cost where c > 0; or with free_step the step length each would choose at (V, G)
// (docs/swing-cost.md); after its checks (UsageError).
nlohmann::json CollisionalReport(const CollisionalArgs& args);

struct BoundariesArgs {
  std::string steps = "0.05:1.9:186";
  std::string output;  // empty: standard output
  int jobs = 0;        // 0: all cores
  double slope = 0;    // G [rad], positive uphill
};
int RunBoundaries(const BoundariesArgs& args);
// The step lengths of `args` and the analytic boundaries at each, as `boundaries` prints them, after
// its checks (UsageError; the output path is not checked).
std::pair<std::vector<double>, std::vector<GaitBoundaries>> BoundariesTable(const BoundariesArgs& args);

struct MapArgs {
  std::string speeds = "0.1:2.0:24";
  std::string steps = "0.1:1.9:24";
  std::string curve_steps = "0.5,1.0";  // Fig. 4: cost against V at these D
  std::vector<int> knots = {8, 16, 32};
  int starts = 3;                             // walking-, running- and pendular-like
  double refine = 2e-5;                       // SolveOptions::refine_tol; 0: the grids of --knots only
  int max_knots = 256;                        // SolveOptions::max_intervals
  double force_max = 1e5;                     // as optimize's
  double force_min = 0.0, min_stance = 1e-3;  // no flags: the paper's
  double smoothing = GaitProblem{}.smoothing;
  double smoothing_speed = GaitProblem{}.smoothing_speed;
  int end_refinement = 2;  // m of (T11); 0: the paper's even grid
  double slope = 0;        // G [rad], positive uphill
  // c[, k] of C_swing (docs/swing-cost.md): the same for every gait of a cell, so no cell's solve
  // or label depends on it; map.csv adds it to each cell.
  std::vector<double> swing_cost = {0};
  double tendon_stiffness =
      std::numeric_limits<double>::infinity();  // k of a series tendon; inf: rigid (T13)
  std::uint64_t seed = 1;
  int piece_length = 0;         // SweepSpec::piece_length; 0: whole chains
  int jobs = 0;                 // 0: all cores
  std::string solver = "auto";  // SetSolver (app/solver.h)
  std::vector<std::string> ipopt_options;
  std::string out_dir = "gaitopt-map";
  bool figures = true;
  // No progress and no summary: the Python layer's quiet (the CLI has no such flag).
  bool quiet = false;
  // Set from another thread to abandon the sweep: RunMap then throws Interrupted, and the cells
  // finished so far stay in out_dir for a resume. Null: never stopped.
  const std::atomic<bool>* stop = nullptr;
};
// UsageError for a bad flag, or an out_dir whose cells file holds another sweep or is damaged;
// EnvironmentError where a file cannot be written or the figures script fails.
int RunMap(const MapArgs& args, const std::string& command_line);

struct RunArgs {
  std::string out_dir = "gaitopt-out";
  std::vector<int> knots = {8, 16, 32};
  int starts = 4;
  std::uint64_t seed = 1;
  int end_refinement = 2;       // m of (T11)
  double refine = 2e-5;         // SolveOptions::refine_tol of the canonical gaits, as optimize's
  int max_knots = 256;          // SolveOptions::max_intervals
  std::string solver = "auto";  // of the canonical gaits and the map (app/solver.h)
  std::vector<std::string> ipopt_options;
  std::string map_speeds = "0.2:1.8:9";  // the coarse map of the main job
  std::string map_steps = "0.2:1.8:9";
  bool map = true;
  double slope = 0;          // G [rad] of the canonical gaits and the map
  double slope_gaits = 0.1;  // the walk at (0.5, 0.5) also uphill at +G and downhill at -G; 0: not
  std::vector<double> work_weights = {1, 0};  // B1, B2 of C_w (S2c), of every gait
  std::vector<double> swing_cost = {0};       // c[, k] of C_swing (docs/swing-cost.md), of every gait
  double tendon_stiffness =
      std::numeric_limits<double>::infinity();  // k of a series tendon; inf: rigid (T13)
  // The chosen gait: the free-step optimum at this V with this swing cost (docs/swing-cost.md,
  // "The chosen gait"); 0: none.
  double chosen_speed = 0.5;
  std::vector<double> chosen_swing_cost = {0.01};
  // The tendon gait: V, D and the stiffness k of a series tendon (docs/tendon.md), at Srinivasan
  // (2011)'s point, where the spring does nearly all the leg's work; {0}: none.
  std::vector<double> tendon_gait = {0.39, 1.38, 16};
  int width = 640, height = 480, fps = 30;
  int video_steps = 3;
};
int RunMainJob(const RunArgs& args, const std::string& command_line);

struct SlopesArgs {
  std::optional<double> speed, step;   // both or neither; neither: a walking and a running point
  std::string slopes = "-0.3:0.3:25";  // G [rad], start:stop:count or a,b,c
  std::vector<double> work_weights = {4.0, 1.0 / 1.2};  // Margaria's efficiencies (S21)
  std::vector<double> swing_cost = {0};                 // c[, k] of C_swing (docs/swing-cost.md)
  double tendon_stiffness =
      std::numeric_limits<double>::infinity();  // k of a series tendon; inf: rigid (T13)
  std::vector<int> knots = {8, 16, 32};
  int starts = 4;
  std::uint64_t seed = 1;
  double refine = 2e-5;
  int max_knots = 256;
  int end_refinement = 2;
  int jobs = 0;  // slopes solved side by side; 0: all cores
  std::string solver = "auto";
  std::vector<std::string> ipopt_options;
  std::string out_dir = "gaitopt-slopes";
  bool figures = true;
};
// The optimum and its costs against slope at fixed (V, D) (docs/collisional.md, S21-S22):
// DIR/slopes.csv, slopes_analytic.csv, slopes.json, gaits/, fig5_slope.png.
int RunSlopes(const SlopesArgs& args, const std::string& command_line);

struct ChooseArgs {
  std::string speeds = "0.1:2.0:40";  // V, start:stop:count or a,b,c
  std::vector<double> swing_cost;     // c[, k] of C_swing (docs/swing-cost.md); required
  double tendon_stiffness =
      std::numeric_limits<double>::infinity();  // k of a series tendon; inf: rigid (T13)
  bool free_step = true;                        // always: the step is what `choose` finds
  std::string free_step_range = "0.05:1.9";     // A:B, the bounds of D
  double slope = 0;                             // G [rad], positive uphill
  std::vector<double> work_weights = {1, 0};    // B1, B2 of C_w (S2c)
  std::vector<int> knots = {8, 16, 32};
  int starts = 4;
  std::uint64_t seed = 1;
  double refine = 2e-5;
  int max_knots = 256;
  int end_refinement = 2;
  int jobs = 0;  // speeds solved side by side; 0: all cores
  std::string solver = "auto";
  std::vector<std::string> ipopt_options;
  std::string out_dir = "gaitopt-choose";
  bool figures = true;
};
// The gait a biped would choose at each speed: the free-step optimum with the swing cost
// (docs/swing-cost.md, "The chosen gait"): DIR/choose.csv, choose_analytic.csv, choose.json,
// gaits/, fig6_choose.png.
int RunChoose(const ChooseArgs& args, const std::string& command_line);

struct PlotArgs {
  std::string gait_file;
  std::string output;              // PNG, SVG or PDF
  int width = 1000, height = 900;  // pixels
};
// Draws one gait's leg force, leg length and leg power over one step, every grid of its file.
int RunPlot(const PlotArgs& args);

}  // namespace gaitopt::cli

#endif  // GAITOPT_APP_COMMANDS_H_
