// gaitopt run, the main job: the canonical gaits optimised, replayed and rendered, Fig. 2, the
// coarse map with Fig. 3 and 4, and DIR/report.md. Everything a later stage reads is checked
// before the first, so that no minutes of work end in exit 2.
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <future>
#include <iostream>

#include "app/commands.h"
#include "app/internal.h"
#include "app/provenance.h"
#include "app/resources.h"
#include "app/solver.h"
#include "app/subprocess.h"

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

// What `run` does, once its arguments are checked.
struct RunPlan {
  std::vector<RunGait> gaits;
  std::vector<GaitProblem> problems;  // of each gait
  SolveOptions options;
};

std::string PathIn(const RunArgs& args, const std::string& name) {
  return (fs::path(args.out_dir) / name).string();
}

// The coarse map `run` makes in DIR/map: map's defaults but for run's flags.
MapArgs CoarseMap(const RunArgs& args) {
  MapArgs map;
  map.speeds = args.map_speeds;
  map.steps = args.map_steps;
  map.knots = args.knots;
  map.end_refinement = args.end_refinement;
  map.seed = args.seed;
  map.max_knots = args.max_knots;
  map.solver = args.solver;
  map.ipopt_options = args.ipopt_options;
  map.slope = args.slope;
  map.tendon_stiffness = args.tendon_stiffness;
  map.out_dir = PathIn(args, "map");
  return map;
}

// The options of the coarse map's cells files by the flags of `run` that set them; the others
// are map's defaults, which run does not change.
const MapFlagNames kRunMapFlags = {{"speeds", "--map-speeds"},
                                   {"steps", "--map-steps"},
                                   {"fig4.steps", "the Fig. 4 step lengths"},
                                   {"knots", "--knots"},
                                   {"seed", "--seed"},
                                   {"max_intervals", "--max-knots"},
                                   {"end_refinement", "--end-refinement"},
                                   {"slope", "--slope"},
                                   {"tendon_stiffness", "--tendon-stiffness"},
                                   {"solver", "--solver"},
                                   {"solver_options", "--ipopt-option"}};

// Every check of `run`, in the order the stages need them; UsageError naming the flag.
RunPlan PlanRun(const RunArgs& args) {
  // The canonical gaits, one point well inside each region of the paper's Fig. 3, on --slope; and
  // the walk uphill and downhill (--slope-gaits), where the slope's own physics shows (S2, S17).
  RunPlan plan;
  plan.gaits = {{"walking", 0.5, 0.5, args.slope},
                {"pendular_running", 0.7, 1.0, args.slope},
                {"impulsive_running", 1.5, 0.5, args.slope}};
  if (args.slope_gaits != 0) {
    plan.gaits.push_back({"walking_uphill", 0.5, 0.5, std::abs(args.slope_gaits)});
    plan.gaits.push_back({"walking_downhill", 0.5, 0.5, -std::abs(args.slope_gaits)});
  }
  std::vector<ProblemPoint> points;
  for (const RunGait& c : plan.gaits) points.push_back({c.speed, c.step, c.slope});
  const ProblemArgs shared = ProblemArgsOf(args, std::move(points));
  OwnChecks own;
  // Before the gaits at +-G are checked, so that a bad --slope-gaits is named as such.
  own.after_grids = [&] {
    if (!std::isfinite(args.slope_gaits) || !(std::abs(args.slope_gaits) < 0.5))
      throw UsageError("--slope-gaits = " + std::to_string(args.slope_gaits) +
                       ": must satisfy |G| < 0.5 rad");
  };
  own.before_solver = [&] {
    if (args.video_steps < 1) throw UsageError("--video-steps must be at least 1");
  };
  ProblemSetup setup = BuildProblems(shared, own);  // UsageError on a bad slope, weights or grid
  plan.problems = std::move(setup.problems);
  if (!(std::isfinite(args.chosen_speed) && args.chosen_speed >= 0))
    throw UsageError("--chosen-speed = " + std::to_string(args.chosen_speed) + ": must be finite and >= 0");
  if (args.chosen_speed > 0) {
    // The chosen gait: run's problem at V with D free and the chosen swing cost.
    ProblemArgs chosen = ProblemArgsOf(args, {{args.chosen_speed, 0.0, args.slope}});
    chosen.free_step = true;
    chosen.swing_cost = args.chosen_swing_cost;
    plan.problems.push_back(BuildProblems(chosen).problems.front());
    plan.gaits.push_back({"chosen_gait", args.chosen_speed, 0.0, args.slope});
  }
  if (args.tendon_gait != std::vector<double>{0}) {
    // The tendon gait: run's problem at (V, D) with the tendon's stiffness k.
    if (args.tendon_gait.size() != 3)
      throw UsageError("--tendon-gait: expected V,D,k (or 0 for none), got " +
                       std::to_string(args.tendon_gait.size()) + " numbers");
    ProblemArgs tendon = ProblemArgsOf(args, {{args.tendon_gait[0], args.tendon_gait[1], args.slope}});
    tendon.tendon_stiffness = args.tendon_gait[2];
    try {
      plan.problems.push_back(BuildProblems(tendon).problems.front());
    } catch (const UsageError& e) {
      throw UsageError(std::string("--tendon-gait: ") + e.what());
    }
    plan.gaits.push_back({"tendon_gait", args.tendon_gait[0], args.tendon_gait[1], args.slope});
  }
  // The same refinement as `optimize` and the map; each gait's independent solves on every core
  // (the gaits run side by side, and the pendular run lasts longest).
  plan.options = std::move(setup.options);
  plan.options.jobs = 0;
  // Everything a later stage reads is checked before the first: no minutes of work end in exit 2.
  if (args.map) MapRanges(args.map_speeds, args.map_steps, "--map-speeds", "--map-steps");
  if (args.fps < 1 || args.fps > 240)
    throw UsageError("--fps = " + std::to_string(args.fps) + ": must be in [1, 240]");
  try {
    render::CheckFrameSize(*LoadModel(""), args.width, args.height);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  CheckFfmpeg();
  CheckOutputDir(args.out_dir, (fs::path(args.out_dir) / "report.md").string());
  // Last: a DIR/map that holds another sweep's cells (a run with other flags) would be refused
  // at stage 3, after minutes of work, leaving DIR half old, half new.
  if (args.map) CheckMapFolder(PlanMap(CoarseMap(args), false), kRunMapFlags);
  return plan;
}

// Stage 1: the gaits side by side, their files and summaries; raises `status` to the worst.
std::vector<OptimizeResult> OptimizeGaits(const RunArgs& args, const RunPlan& plan,
                                          const std::string& command_line, int& status) {
  std::vector<std::future<OptimizeResult>> jobs;
  for (const GaitProblem& p : plan.problems) {
    jobs.push_back(
        std::async(std::launch::async, [p, options = plan.options] { return Optimize(p, options); }));
  }
  std::vector<OptimizeResult> results;
  for (size_t i = 0; i < jobs.size(); ++i) {
    results.push_back(jobs[i].get());
    const OptimizeResult& r = results.back();
    const std::string& name = plan.gaits[i].name;
    const std::string base = PathIn(args, name);
    const nlohmann::json provenance = MakeProvenance(command_line, OptionsJson(r.problem, r.options));
    const std::vector<std::string> warnings = OptimizeWarnings(r);
    WriteOutput(base + ".json", GaitJson(r, provenance, warnings).dump(1) + "\n");
    std::cout << name << " -> " << base << ".json\n";
    PrintSummary(r, std::cout);
    PrintWarnings(warnings, (name + ": ").c_str());
    if (r.status != SolveStatus::kConverged) status = std::max(status, ExitStatus(r.status));
  }
  return results;
}

// Stage 2: each converged gait replayed in MuJoCo, with its report.
std::vector<std::optional<sim::ReplayReport>> ReplayGaits(const RunArgs& args, const RunPlan& plan,
                                                          const std::vector<OptimizeResult>& results,
                                                          const sim::Model& model,
                                                          const std::string& command_line) {
  std::vector<std::optional<sim::ReplayReport>> replays(results.size());
  for (size_t i = 0; i < results.size(); ++i) {
    const OptimizeResult& r = results[i];
    if (r.status != SolveStatus::kConverged) continue;
    const sim::ReplayOptions replay_options;
    replays[i] = sim::Replay(model, r.problem, r.z, replay_options);
    const nlohmann::json j = ReplayJson(*replays[i], replay_options, r.features.label, r.problem,
                                        MakeProvenance(command_line, OptionsJson(r.problem, r.options)));
    WriteOutput(PathIn(args, plan.gaits[i].name) + ".replay.json", j.dump(1) + "\n");
    std::cout << plan.gaits[i].name << ":\n";
    PrintReplay(*replays[i], std::cout);
  }
  return replays;
}

// Stage 4: a video and a still of each converged gait.
void RenderGaits(const RunArgs& args, const RunPlan& plan, const std::vector<OptimizeResult>& results,
                 const sim::Model& model) {
  render::VideoOptions video;
  video.width = args.width;
  video.height = args.height;
  video.fps = args.fps;
  video.steps = args.video_steps;
  const SigpipeIgnored sigpipe_ignored;
  for (size_t i = 0; i < results.size(); ++i) {
    const OptimizeResult& r = results[i];
    if (r.status != SolveStatus::kConverged) continue;
    const std::string base = PathIn(args, plan.gaits[i].name);
    const render::Caption caption = CaptionOf(GaitLabelName(r.features.label), r.problem, AnswerCost(r));
    video.progress = FrameProgress(base + ".mp4");
    try {
      const int frames = render::RenderVideo(model, r.problem, r.z, caption, video, base + ".mp4");
      render::StillOptions still;
      still.width = std::min(2 * args.width, 1280);
      still.height = args.height;
      render::RenderStill(model, r.problem, r.z, caption, still, base + ".png");
      std::cout << base << ".mp4: " << frames << " frames; " << base << ".png\n";
    } catch (const std::runtime_error& e) {
      throw EnvironmentError(e.what());  // the sizes were checked before stage 1: ffmpeg, OSMesa or the disk
    }
  }
}

// Stage 3: the coarse map in DIR/map; its summary, or null where it was skipped. Sets `status`
// to the map's where it failed.
nlohmann::json RunCoarseMap(const RunArgs& args, const std::string& command_line, int& status) {
  if (!args.map) return nullptr;
  const MapArgs map = CoarseMap(args);
  const int map_status = RunMap(map, command_line);
  if (map_status != kExitOk) {
    status = map_status;
    return nullptr;
  }
  nlohmann::json summary;
  std::ifstream in(PathIn(args, "map/summary.json"));
  in >> summary;
  return summary;
}

}  // namespace

int RunMainJob(const RunArgs& args, const std::string& command_line) {
  const RunPlan plan = PlanRun(args);
  const auto t0 = std::chrono::steady_clock::now();
  const auto stage = [&](int k, const std::string& what) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[stage %d/6, %.0f s] %s\n", k, s, what.c_str());
    std::fflush(stdout);
  };

  std::string gaits = "optimising the walk, the pendular run and the impulsive run";
  if (args.slope_gaits != 0) gaits += "; the walk uphill and downhill";
  if (args.chosen_speed > 0) gaits += "; the chosen gait";
  if (args.tendon_gait != std::vector<double>{0}) gaits += "; the tendon gait";
  stage(1, gaits);
  int status = kExitOk;
  const std::vector<OptimizeResult> results = OptimizeGaits(args, plan, command_line, status);

  stage(2, "replaying each gait in MuJoCo");
  const auto model = LoadModel("");
  const std::vector<std::optional<sim::ReplayReport>> replays =
      ReplayGaits(args, plan, results, *model, command_line);

  // The map before the videos: OSMesa's renderer leaves threads running, and a map forks its
  // worker processes only from a process with one thread (map/process_sweep.h).
  stage(3, args.map ? "the coarse gait map, Fig. 3 and Fig. 4" : "the map is skipped (--no-map)");
  int map_status = kExitOk;
  const nlohmann::json map_summary = RunCoarseMap(args, command_line, map_status);

  stage(4, "rendering videos and stills");
  RenderGaits(args, plan, results, *model);

  stage(5, "the Fig. 2 force and length profiles");
  const std::string fig2 = DataPath("scripts/fig2_profiles.py");
  if (RunProgram({GAITOPT_PYTHON, fig2, "--", PathIn(args, "fig2_profiles.png"), PathIn(args, "walking.json"),
                  PathIn(args, "impulsive_running.json"), PathIn(args, "pendular_running.json")}) != 0)
    throw EnvironmentError("the Fig. 2 script " + fig2 + " failed; it needs python3-matplotlib");
  if (map_status != kExitOk) return map_status;

  stage(6, "writing the report");
  WriteOutput(PathIn(args, "report.md"),
              RunReport(args, command_line, plan.options, plan.gaits, results, replays, map_summary));
  std::cout << "report: " << PathIn(args, "report.md") << "\n";
  return status;
}

}  // namespace gaitopt::cli
