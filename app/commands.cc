#include "app/commands.h"

#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <future>
#include <iostream>
#include <optional>
#include <sstream>

#include "build_info.h"
#include "app/gait_output.h"
#include "app/provenance.h"
#include "app/resources.h"
#include "app/solver.h"
#include "app/subprocess.h"
#include "io/gait_file.h"
#include "analytic/collisional.h"
#include "optimize/optimize.h"
#include "render/render.h"
#include "sim/sim.h"

namespace gaitopt::cli {
namespace {

namespace fs = std::filesystem;

GaitProblem ProblemFrom(const OptimizeArgs& a) {
  GaitProblem p;
  p.speed = a.speed;
  p.step_length = a.step;
  p.intervals = a.knots.empty() ? 2 : a.knots.front();
  p.force_max = a.force_max;
  p.force_min = a.force_min;
  p.min_stance = a.min_stance;
  p.smoothing = a.smoothing;
  p.smoothing_speed = a.smoothing_speed;
  p.end_refinement = a.end_refinement;
  p.slope = a.slope;
  if (a.work_weights.size() != 2) {
    throw UsageError("--work-weights: expected two numbers B1,B2, got " +
                     std::to_string(a.work_weights.size()));
  }
  p.positive_work_weight = a.work_weights[0];
  p.negative_work_weight = a.work_weights[1];
  try {
    for (int n : a.knots) {
      p.intervals = n;
      ValidateProblem(p);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--") + e.what());
  }
  return p;
}

SolveOptions SolveOptionsFrom(const std::vector<int>& knots, int starts, std::uint64_t seed) {
  SolveOptions o;
  o.intervals = knots;
  o.starts = starts;
  o.seed = seed;
  return o;
}

// The external solver's settings by name; empty for SLSQP, whose settings are ftol_rel, xtol_rel.
nlohmann::json SolverSettingsJson(const SolveOptions& o) {
  nlohmann::json settings = nlohmann::json::object();
  if (o.solver) {
    for (const auto& [name, value] : o.solver->settings) settings[name] = value;
    settings["slsqp_fallback_max_knots"] = o.slsqp_fallback_max_intervals;
    for (const auto& [name, value] : o.solver->user_options) settings["options"][name] = value;
  }
  return settings;
}

}  // namespace

nlohmann::json OptionsJson(const GaitProblem& p, const SolveOptions& o) {
  return {{"speed", p.speed},
          {"step", p.step_length},
          {"slope", p.slope},
          {"work_weights", {p.positive_work_weight, p.negative_work_weight}},
          {"knots", o.intervals},
          {"refine", o.refine_tol},
          {"max_knots", o.max_intervals},
          {"starts", o.starts},
          {"seed", o.seed},
          {"force_max", p.force_max},
          {"force_min", p.force_min},
          {"min_stance", p.min_stance},
          {"smoothing", p.smoothing},
          {"smoothing_speed", p.smoothing_speed},
          {"end_refinement", p.end_refinement},
          {"feasibility_tol", o.feasibility_tol},
          {"ftol_rel", o.ftol_rel},
          {"xtol_rel", o.xtol_rel},
          {"solver", SolverName(o)},
          {"solver_settings", SolverSettingsJson(o)}};
}

namespace {

int ExitStatus(SolveStatus s) {
  switch (s) {
    case SolveStatus::kConverged: return kExitOk;
    case SolveStatus::kInfeasible: return kExitInfeasible;
    case SolveStatus::kFailed: return kExitFailed;
  }
  return kExitFailed;
}

void PrintSummary(const OptimizeResult& r, std::ostream& os) {
  const GaitProblem& p = r.problem;
  int iterations = 0;
  for (const SolveRecord& s : r.solves) iterations += s.evaluations;
  const SolveRecord& reported = r.solves[r.solve_index];
  char line[256];
  const auto out = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    os << line << "\n";
  };
  char slope[48] = "";
  if (p.slope != 0) std::snprintf(slope, sizeof slope, ", slope G = %g rad", p.slope);
  if (p.end_refinement > 0) {
    out("V = %g, D = %g%s, N = %d (finest, end refinement %d), %zu solves", p.speed, p.step_length, slope,
        p.intervals, p.end_refinement, r.solves.size());
  } else {
    out("V = %g, D = %g%s, N = %d (finest, even grid), %zu solves", p.speed, p.step_length, slope,
        p.intervals, r.solves.size());
  }
  out("  status            %s  (%s: %s, start %s)", SolveStatusName(r.status), reported.solver.c_str(),
      reported.solver_result.c_str(), StartKindName(reported.start));
  out("  max violation     %.3g", r.max_violation);
  if (r.status == SolveStatus::kConverged) {
    out("  gait              %s  (flight %.3f, stance on arc %.3f, %d force pulse(s))",
        GaitLabelName(r.features.label), r.features.flight_fraction, r.features.pendular_fraction,
        r.features.force_pulses);
    out("  cost C            %.6f  (positive work %.6f, negative work %.6f)", r.trajectory.cost,
        r.trajectory.positive_work, r.trajectory.negative_work);
    if (!p.unweighted()) {
      out("  cost C_w          %.6f  (B1 C + B2 |W-|/D, B = %g, %g; |W-|/D = %.6f)",
          r.trajectory.cost_weighted, p.positive_work_weight, p.negative_work_weight,
          r.trajectory.cost_negative);
      if (r.cost_weighted_extrapolated_quadratic)
        out("  C_w,inf           %.6f  (1/n, 1/n2)", *r.cost_weighted_extrapolated_quadratic);
    }
    if (p.slope != 0) {
      // The periodic gait is raised by D sin G per step, all of it by the leg (docs/collisional.md, S2a).
      out("  net leg work      %.6f  (W+ + W-; D sin G = %.6f: the lift per step)",
          r.trajectory.positive_work + r.trajectory.negative_work, p.step_length * std::sin(p.slope));
    }
    // n = tau_s / h, the grid size the fits use (N on the even grid; T11 in docs/transcription.md).
    if (r.cost_extrapolated) out("  C_inf (1/n)       %.6f  (n = tau_s/h)", *r.cost_extrapolated);
    if (r.cost_extrapolated_quadratic) out("  C_inf (1/n, 1/n2) %.6f", *r.cost_extrapolated_quadratic);
    if (r.observed_order)
      out("  observed order    %.2f  (C - C_inf ~ n^-p on the three finest; 1 expected)", *r.observed_order);
  } else {
    out("  cost C            none: the solve did not converge to a feasible gait");
  }
  std::optional<CollisionalGaits> analytic;
  std::optional<double> slope_optimum;
  if (p.slope != 0) {
    // The slope's collisional gaits (docs/collisional.md, S3-S18).
    const SlopeCollisionalGaits gaits = CollisionalOnSlope(p.speed, p.step_length, p.slope);
    slope_optimum = gaits.optimal_cost;
    if (gaits.walking) {
      const SlopeWalk& walk = *gaits.walking;
      out("  analytic walking  %.6f  (%s; |W-|/D %.6f)", walk.cost,
          walk.feasible              ? "feasible"
          : walk.pushoff_impulse < 0 ? "infeasible: the push-off would pull"
                                     : "infeasible",
          -walk.negative_work / p.step_length);
    } else {
      out("  analytic walking  none: V below the arc's slowest traverse at this slope");
    }
    out("  analytic running  %.6f", gaits.impulsive_running.cost);
    if (gaits.passive_walking.exists)
      out("  passive walking   at V = %.6f (no push-off; C = 0 there)", *gaits.passive_walking.speed);
    out("  analytic optimum  %.6f  (%s: the cheapest collisional gait on the slope)", gaits.optimal_cost,
        GaitLabelName(gaits.optimal));
    if (gaits.pendular_running && !gaits.pendular_running->complete)
      out("                    (an upper bound: the pendular family's continuation stopped early, S16)");
    out("  lower bound       %.6f  (max(0, sin G), S2b)", std::max(0.0, std::sin(p.slope)));
  } else {
    try {
      const CollisionalWalk walk = InvertedPendulumWalk(p.speed, p.step_length);
      out("  analytic walking  %.6f  (%s)", walk.cost,
          walk.feasible ? "feasible" : "infeasible: leg would pull");
    } catch (const std::invalid_argument&) {
      out("  analytic walking  none: V below the closed-form arc time's range (about D/30)");
    }
    out("  analytic running  %.6f", ImpulsiveRunCost(p.speed, p.step_length));
    try {
      analytic = Collisional(p.speed, p.step_length);
    } catch (const std::invalid_argument&) {
    }
    if (analytic) {
      // The cheapest collisional gait, the optimum of the pendular family over its angle phi: the
      // number C_inf converges to (docs/collisional.md).
      out("  analytic optimum  %.6f  (%s, phi = %.4f rad: the optimal collisional gait)",
          analytic->optimal_cost, GaitLabelName(analytic->optimal), analytic->pendular_running.angle);
    } else {
      out("  analytic optimum  none: V below the closed-form arc time's range (about D/30)");
    }
  }
  if (r.status == SolveStatus::kConverged) {
    const CostAnswer answer = AnswerCost(r);
    char error[48] = "";
    if (answer.estimated_error) std::snprintf(error, sizeof error, " ± %.1e", *answer.estimated_error);
    char versus[96] = "";
    if (analytic) {
      std::snprintf(versus, sizeof versus, "  (%+.1e relative to the analytic optimum)",
                    answer.value / analytic->optimal_cost - 1);
    } else if (slope_optimum) {
      std::snprintf(versus, sizeof versus, "  (%+.1e relative to the analytic optimum)",
                    (answer.value - *slope_optimum) / CostErrorScale(*slope_optimum, p.slope));
    }
    out("  answer            %s %.6f%s%s", answer.source, answer.value, error, versus);
  }
  out("  iterations        %d  (%s, all solves)", iterations,
      r.options.solver ? "IPOPT iterations, and SLSQP's objective evaluations where it fell back"
                       : "objective evaluations");
  out("  time              %.3f s", r.seconds);
}

}  // namespace

// The gait file of `r` (docs/gait-file.md) with "the answer" (AnswerCost) next to the analytic
// optimum, and the warnings of OptimizeWarnings.
nlohmann::json GaitJson(const OptimizeResult& r, nlohmann::json provenance,
                        const std::vector<std::string>& warnings) {
  nlohmann::json j = GaitFileToJson(MakeGaitFile(r, std::move(provenance)));
  const CostAnswer answer = AnswerCost(r);
  nlohmann::json optimum = nullptr;
  try {
    const GaitProblem& p = r.problem;
    if (p.slope != 0) {
      const SlopeCollisionalGaits a = CollisionalOnSlope(p.speed, p.step_length, p.slope);
      optimum = {
          {"gait", GaitLabelName(a.optimal)},
          {"cost", a.optimal_cost},
          {"relative_error", (answer.value - a.optimal_cost) / CostErrorScale(a.optimal_cost, p.slope)}};
    } else {
      const CollisionalGaits a = Collisional(p.speed, p.step_length);
      optimum = {{"gait", GaitLabelName(a.optimal)},
                 {"cost", a.optimal_cost},
                 {"relative_error", answer.value / a.optimal_cost - 1}};
    }
  } catch (const std::invalid_argument&) {
  }
  j["answer"] = {
      {"cost", answer.value},
      {"source", answer.source},
      {"estimated_error", answer.estimated_error ? nlohmann::json(*answer.estimated_error) : nullptr},
      {"optimal_collisional", optimum}};
  j["warnings"] = warnings;
  return j;
}

namespace {

// Writes each warning to stderr as one line.
void PrintWarnings(const std::vector<std::string>& warnings, const char* what) {
  for (const std::string& w : warnings) std::cerr << "gaitopt: warning: " << what << w << "\n";
}

nlohmann::json StateJson(const MassState& s) {
  return {{"x", s.x}, {"y", s.y}, {"xdot", s.xdot}, {"ydot", s.ydot}};
}

nlohmann::json ReplayJson(const sim::ReplayReport& r, const sim::ReplayOptions& o, GaitLabel gait,
                          const GaitProblem& problem, nlohmann::json provenance) {
  nlohmann::json steps = nlohmann::json::array();
  for (const sim::StepReport& s : r.steps) {
    steps.push_back({{"periodicity_residual", s.periodicity_residual},
                     {"positive_work", s.positive_work},
                     {"negative_work", s.negative_work},
                     {"cost", s.cost},
                     {"max_leg_length", s.max_leg_length},
                     {"min_leg_force", s.min_leg_force},
                     {"min_height", s.min_height},
                     {"touchdown", StateJson(s.touchdown)},
                     {"next_touchdown", StateJson(s.next_touchdown)}});
  }
  nlohmann::json multipliers = nlohmann::json::array(), monodromy = nlohmann::json::array();
  for (const auto& mu : r.floquet_multipliers) {
    multipliers.push_back({{"re", mu.real()}, {"im", mu.imag()}, {"abs", std::abs(mu)}});
  }
  if (!r.floquet_multipliers.empty()) {
    for (int i = 0; i < 4; ++i)
      monodromy.push_back({r.monodromy(i, 0), r.monodromy(i, 1), r.monodromy(i, 2), r.monodromy(i, 3)});
  }
  return {{"schema", "gaitopt.replay/1"},
          {"timestep", o.timestep},
          {"timestep_count", r.timestep_count},
          {"periodicity_residual", r.periodicity_residual},
          {"cost_mujoco", r.cost_mujoco},
          {"cost_optimizer", r.cost_optimizer},
          {"work_relative_error", r.work_relative_error},
          {"net_work", r.net_work},
          {"net_work_residual", r.net_work_residual},
          {"max_leg_length", r.max_leg_length},
          {"min_leg_force", r.min_leg_force},
          {"floquet_multipliers", multipliers},
          {"warnings", r.warnings},
          {"stability", r.floquet_multipliers.empty() ? nlohmann::json()
                                                      : nlohmann::json(sim::StabilityName(r.stability))},
          {"growth_per_step",
           r.floquet_multipliers.empty() ? nlohmann::json() : nlohmann::json(r.growth_per_step)},
          {"monodromy", monodromy},
          {"mujoco_warnings", r.mujoco_warnings},
          {"smallest_timestep", r.smallest_timestep},
          {"min_height", r.min_height},
          {"steps", steps},
          {"gait", GaitLabelName(gait)},
          {"speed", problem.speed},
          {"step", problem.step_length},
          {"slope", problem.slope},
          {"provenance", std::move(provenance)}};
}

void PrintReplay(const sim::ReplayReport& r, std::ostream& os) {
  char line[512];
  const auto out = [&](const char* fmt, auto... args) {
    std::snprintf(line, sizeof line, fmt, args...);
    os << line << "\n";
  };
  out("MuJoCo replay, %zu step(s), %d RK4 steps in the first (shortest %.3g)", r.steps.size(),
      r.timestep_count, r.smallest_timestep);
  out("  periodicity residual  %.3g  (first step; last step %.3g)", r.periodicity_residual,
      r.steps.back().periodicity_residual);
  out("  cost MuJoCo           %.9f  (optimizer %.9f, relative error %.2g)", r.cost_mujoco, r.cost_optimizer,
      r.work_relative_error);
  out("  net leg work          %.9f  (W+ + W- per step; off the lift D sin G by %.2g)", r.net_work,
      r.net_work_residual);
  out("  max leg length        %.9f", r.max_leg_length);
  out("  min leg force         %.6g", r.min_leg_force);
  std::string mu;
  for (const auto& m : r.floquet_multipliers) {
    char buf[64];
    std::snprintf(buf, sizeof buf, "%s%.4g%+.4gi", mu.empty() ? "" : ", ", m.real(), m.imag());
    mu += buf;
  }
  if (!mu.empty()) {
    out("  Floquet multipliers   %s  (first: free horizontal position)", mu.c_str());
    out("  stability             %s: a touchdown perturbation is multiplied by %.6g per step "
        "(largest non-trivial |multiplier|)",
        sim::StabilityName(r.stability), r.growth_per_step);
  }
  out("  MuJoCo warnings       %d", r.mujoco_warnings);
  for (const std::string& w : r.warnings) out("  warning: %s", w.c_str());
}

// Reads a gait file; a file that cannot be used is bad input.
GaitFile ReadGait(const std::string& path) {
  try {
    return ReadGaitFile(path);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

// The video overlay's caption: the gait and "the answer" (AnswerCost) with its source.
render::Caption CaptionOf(const std::string& gait, const GaitProblem& problem, double cost,
                          std::optional<double> cost_extrapolated,
                          std::optional<double> cost_extrapolated_quadratic) {
  const CostAnswer answer = AnswerCost(cost, cost_extrapolated, cost_extrapolated_quadratic);
  return {gait, problem.speed, problem.step_length, answer.value, answer.source};
}

// Progress of a video on stderr: a line redrawn in place on a terminal, a plain line every 10 %
// otherwise (from 10 %: the first frames also make the GL contexts, and their rate misleads).
std::function<void(int, int)> FrameProgress(const std::string& name) {
  const auto t0 = std::chrono::steady_clock::now();
  const bool tty = ::isatty(STDERR_FILENO);
  return [name, t0, tty, last_decile = 0](int done, int total) mutable {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    const double fps = s > 0 ? done / s : 0.0;
    char line[200];
    std::snprintf(line, sizeof line, "%s: %d/%d frames, %.1f frames/s, ETA %.0f s", name.c_str(), done, total,
                  fps, fps > 0 ? (total - done) / fps : 0.0);
    if (tty) {
      std::cerr << "\r" << line << (done == total ? "\n" : " ") << std::flush;
    } else if (done == total || done * 10 / total != last_decile) {
      last_decile = done * 10 / total;
      std::cerr << line << "\n";
    }
  };
}

}  // namespace

std::unique_ptr<sim::Model> LoadModel(const std::string& path) {
  try {
    return std::make_unique<sim::Model>(path.empty() ? DataPath("models/point_mass_leg.xml") : path);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
}

// Refuses an output path whose directory is missing or not writable, before any work is done.
void CheckWritable(const std::string& path) {
  if (path.empty()) return;
  if (fs::is_directory(path)) throw UsageError(path + ": output path is a directory");
  const fs::path dir = fs::path(path).parent_path().empty() ? fs::path(".") : fs::path(path).parent_path();
  if (!fs::is_directory(dir)) throw UsageError(path + ": directory " + dir.string() + " does not exist");
  if (::access(dir.c_str(), W_OK) != 0)
    throw UsageError(path + ": directory " + dir.string() + " is not writable");
}

void CheckSolveArgs(const std::vector<int>& knots, int starts) {
  if (knots.empty()) throw UsageError("--knots: at least one grid size is needed");
  for (int n : knots) {
    if (n < 2) throw UsageError("--knots: N = " + std::to_string(n) + " must be at least 2");
    if (n > 4096) throw UsageError("--knots: N = " + std::to_string(n) + " is above the supported 4096");
  }
  if (starts < 1) throw UsageError("--starts = " + std::to_string(starts) + ": must be at least 1");
}

void CheckRefineArgs(double refine, int max_knots) {
  if (!(refine >= 0 && refine < 1)) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", refine);
    throw UsageError(std::string("--refine = ") + value + ": must be in [0, 1)");
  }
  if (max_knots < 2 || max_knots > 4096)
    throw UsageError("--max-knots = " + std::to_string(max_knots) + ": must be in [2, 4096]");
}

namespace {

// The checks of `render` and `simulate` that need no gait, made before its file is read.
void CheckRenderArgs(const RenderArgs& args) {
  if (args.steps < 1 || args.steps > 1000) {
    throw UsageError("--steps = " + std::to_string(args.steps) + ": must be in [1, 1000]");
  }
  if (!std::isfinite(args.slowmo) || args.slowmo < 0) {
    char value[32];
    std::snprintf(value, sizeof value, "%g", args.slowmo);
    throw UsageError("--slowmo = " + std::string(value) + ": must be finite and positive (0: per gait)");
  }
  if (args.camera != "follow" && args.camera != "fixed")
    throw UsageError("--camera " + args.camera + ": must be follow or fixed");
  CheckWritable(args.output);
  CheckWritable(args.still);
  if (render::FindOnPath("ffmpeg").empty())
    throw UsageError("ffmpeg not found on PATH (Debian package ffmpeg)");
}
void CheckSimulateArgs(const SimulateArgs& args) {
  if (args.steps < 1 || args.steps > 100000) {
    throw UsageError("--steps = " + std::to_string(args.steps) + ": must be in [1, 100000]");
  }
  if (!(args.timestep > 0) || !std::isfinite(args.timestep) || args.timestep > 0.1) {
    throw UsageError("--timestep = " + std::to_string(args.timestep) + ": must be in (0, 0.1]");
  }
  CheckWritable(args.output);
}

}  // namespace

std::string RenderGait(const RenderArgs& args, const GaitFile& gait) {
  CheckRenderArgs(args);
  const auto model = LoadModel(args.model);
  const render::Caption caption = CaptionOf(GaitLabelName(gait.gait), gait.problem, gait.cost,
                                            gait.cost_extrapolated, gait.cost_extrapolated_quadratic);
  render::VideoOptions video;
  video.width = args.width;
  video.height = args.height;
  video.fps = args.fps;
  video.slowmo = args.slowmo;
  video.steps = args.steps;
  video.follow = args.camera == "follow";
  video.progress = FrameProgress(args.output);
  video.stop = args.stop;
  const double stance_time = gait.decision[DecisionLayout::stance_time(gait.problem.intervals)];
  const double slowmo =
      args.slowmo > 0 ? args.slowmo : render::DefaultSlowmo(gait.problem, stance_time, args.steps, args.fps);
  int frames = 0;
  try {
    frames = render::RenderVideo(*model, gait.problem, gait.decision, caption, video, args.output);
    if (!args.still.empty()) {
      render::StillOptions still;
      still.width = args.width;
      still.height = args.height;
      render::RenderStill(*model, gait.problem, gait.decision, caption, still, args.still);
    }
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  char line[240];
  std::snprintf(line, sizeof line,
                "%d frames, %dx%d at %d fps, slow motion %g s per time unit (%.2f s); overlay %s %.6f",
                frames, args.width, args.height, args.fps, slowmo,
                (frames - 1) / static_cast<double>(args.fps), caption.cost_source.c_str(), caption.cost);
  return args.output + ": " + line + (args.still.empty() ? "" : ", still " + args.still);
}

int RunRender(const RenderArgs& args) {
  CheckRenderArgs(args);
  std::cout << RenderGait(args, ReadGait(args.gait_file)) << "\n";
  return kExitOk;
}

nlohmann::json SimulateGait(const SimulateArgs& args, const GaitFile& gait, const std::string& command_line,
                            sim::ReplayReport* report) {
  CheckSimulateArgs(args);
  const auto model = LoadModel(args.model);
  sim::ReplayOptions options;
  options.steps = args.steps;
  options.timestep = args.timestep;
  options.stop = args.stop;
  sim::ReplayReport replay = sim::Replay(*model, gait.problem, gait.decision, options);
  nlohmann::json j = ReplayJson(
      replay, options, gait.gait, gait.problem,
      MakeProvenance(command_line,
                     {{"steps", args.steps},
                      {"timestep", args.timestep},
                      {"model", args.model.empty() ? DataPath("models/point_mass_leg.xml") : args.model},
                      {"gait_provenance", gait.provenance}}));
  if (report) *report = std::move(replay);
  return j;
}

int RunSimulate(const SimulateArgs& args, const std::string& command_line) {
  CheckSimulateArgs(args);
  const GaitFile gait = ReadGait(args.gait_file);
  sim::ReplayReport report;
  nlohmann::json j = SimulateGait(args, gait, command_line, &report);
  if (!args.output.empty()) {
    j["gait_file"] = args.gait_file;
    WriteFileAtomically(args.output, j.dump(1) + "\n");
  }
  PrintReplay(report, std::cout);
  return kExitOk;
}

std::pair<GaitProblem, SolveOptions> OptimizeSetup(const OptimizeArgs& args) {
  CheckSolveArgs(args.knots, args.starts);
  CheckRefineArgs(args.refine, args.max_knots);
  GaitProblem problem = ProblemFrom(args);
  if (args.max_evaluations < 0) throw UsageError("--max-evaluations must be >= 0");
  Jobs(args.jobs);
  SolveOptions options = SolveOptionsFrom(args.knots, args.starts, args.seed);
  options.max_evaluations = args.max_evaluations;
  options.refine_tol = args.refine;
  options.max_intervals = args.max_knots;
  options.jobs = args.jobs;
  SetSolver(args.solver, args.ipopt_options, options);
  return {std::move(problem), std::move(options)};
}

nlohmann::json OptimizeGaitJson(const OptimizeResult& result, const std::string& command_line) {
  return GaitJson(result, MakeProvenance(command_line, OptionsJson(result.problem, result.options)),
                  OptimizeWarnings(result));
}

int RunOptimize(const OptimizeArgs& args, const std::string& command_line) {
  // The problem's flags, then the files, then the solver's (OptimizeSetup repeats the first).
  CheckSolveArgs(args.knots, args.starts);
  CheckRefineArgs(args.refine, args.max_knots);
  ProblemFrom(args);
  CheckWritable(args.output);
  if (!args.report.empty() && !args.simulate) throw UsageError("--report needs --simulate");
  CheckWritable(args.report);
  const auto model = args.simulate ? LoadModel("") : nullptr;
  const auto [problem, options] = OptimizeSetup(args);

  const OptimizeResult result = Optimize(problem, options);
  const std::vector<std::string> warnings = OptimizeWarnings(result);
  // A solve that did not converge leaves no gait file: it holds no gait.
  if (!args.output.empty() && result.status == SolveStatus::kConverged)
    WriteFileAtomically(args.output, OptimizeGaitJson(result, command_line).dump(1) + "\n");
  if (!args.quiet || result.status != SolveStatus::kConverged) PrintSummary(result, std::cout);
  PrintWarnings(warnings, "");
  if (!args.output.empty() && result.status != SolveStatus::kConverged)
    std::cerr << "gaitopt: " << args.output << " not written: the solve "
              << (result.status == SolveStatus::kInfeasible ? "ended infeasible" : "failed") << "\n";
  if (args.simulate && result.status == SolveStatus::kConverged) {
    const sim::ReplayOptions replay_options;
    const sim::ReplayReport report = sim::Replay(*model, result.problem, result.z, replay_options);
    if (!args.report.empty()) {
      const nlohmann::json j = ReplayJson(report, replay_options, result.features.label, problem,
                                          MakeProvenance(command_line, OptionsJson(problem, result.options)));
      WriteFileAtomically(args.report, j.dump(1) + "\n");
    }
    PrintReplay(report, std::cout);
  }
  return ExitStatus(result.status);
}

int RunMainJob(const RunArgs& args, const std::string& command_line) {
  CheckSolveArgs(args.knots, args.starts);
  CheckRefineArgs(args.refine, args.max_knots);
  // The canonical gaits, one point well inside each region of the paper's Fig. 3, on --slope; and
  // the walk uphill and downhill (--slope-gaits), where the slope's own physics shows (S2, S17).
  struct Canonical {
    std::string name;
    double speed, step, slope;
  };
  std::vector<Canonical> gaits = {{"walking", 0.5, 0.5, args.slope},
                                  {"pendular_running", 0.7, 1.0, args.slope},
                                  {"impulsive_running", 1.5, 0.5, args.slope}};
  if (!std::isfinite(args.slope_gaits) || !(std::abs(args.slope_gaits) < 0.5))
    throw UsageError("--slope-gaits = " + std::to_string(args.slope_gaits) + ": must satisfy |G| < 0.5 rad");
  if (args.slope_gaits != 0) {
    gaits.push_back({"walking_uphill", 0.5, 0.5, std::abs(args.slope_gaits)});
    gaits.push_back({"walking_downhill", 0.5, 0.5, -std::abs(args.slope_gaits)});
  }
  std::vector<GaitProblem> problems;
  for (const Canonical& c : gaits) {
    OptimizeArgs o;
    o.speed = c.speed;
    o.step = c.step;
    o.slope = c.slope;
    o.knots = args.knots;
    o.end_refinement = args.end_refinement;
    o.work_weights = args.work_weights;
    problems.push_back(ProblemFrom(o));  // UsageError on a bad slope, weights or grid
  }
  if (args.video_steps < 1) throw UsageError("--video-steps must be at least 1");
  SolveOptions options = SolveOptionsFrom(args.knots, args.starts, args.seed);
  SetSolver(args.solver, args.ipopt_options, options);
  // Everything a later stage reads is checked before the first: no minutes of work end in exit 2.
  if (args.map) MapRanges(args.map_speeds, args.map_steps, "--map-speeds", "--map-steps");
  if (args.fps < 1 || args.fps > 240)
    throw UsageError("--fps = " + std::to_string(args.fps) + ": must be in [1, 240]");
  try {
    render::CheckFrameSize(*LoadModel(""), args.width, args.height);
  } catch (const std::runtime_error& e) {
    throw UsageError(e.what());
  }
  if (render::FindOnPath("ffmpeg").empty())
    throw UsageError("ffmpeg not found on PATH (Debian package ffmpeg)");
  std::error_code ec;
  fs::create_directories(args.out_dir, ec);
  if (ec || !fs::is_directory(args.out_dir))
    throw UsageError(args.out_dir + ": cannot create output directory");
  CheckWritable((fs::path(args.out_dir) / "report.md").string());
  const auto t0 = std::chrono::steady_clock::now();
  const auto stage = [&](int k, const std::string& what) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    std::printf("[stage %d/6, %.0f s] %s\n", k, s, what.c_str());
    std::fflush(stdout);
  };

  stage(1, args.slope_gaits != 0
               ? "optimising the walk, the pendular run and the impulsive run; the walk uphill and downhill"
               : "optimising the walk, the pendular run and the impulsive run");
  // The same refinement as `optimize` and the map; each gait's independent solves on every core
  // (the gaits run side by side, and the pendular run lasts longest).
  options.refine_tol = args.refine;
  options.max_intervals = args.max_knots;
  options.jobs = 0;
  std::vector<std::future<OptimizeResult>> jobs;
  for (const GaitProblem& p : problems) {
    jobs.push_back(std::async(std::launch::async, [p, options] { return Optimize(p, options); }));
  }
  std::vector<OptimizeResult> results;
  int status = kExitOk;
  for (size_t i = 0; i < jobs.size(); ++i) {
    results.push_back(jobs[i].get());
    const OptimizeResult& r = results.back();
    const fs::path base = fs::path(args.out_dir) / gaits[i].name;
    const nlohmann::json provenance = MakeProvenance(command_line, OptionsJson(r.problem, r.options));
    const std::vector<std::string> warnings = OptimizeWarnings(r);
    WriteFileAtomically(base.string() + ".json", GaitJson(r, provenance, warnings).dump(1) + "\n");
    std::cout << gaits[i].name << " -> " << base.string() << ".json\n";
    PrintSummary(r, std::cout);
    PrintWarnings(warnings, (gaits[i].name + ": ").c_str());
    if (r.status != SolveStatus::kConverged) status = std::max(status, ExitStatus(r.status));
  }

  stage(2, "replaying each gait in MuJoCo");
  const auto model = LoadModel("");
  std::vector<std::optional<sim::ReplayReport>> replays(results.size());
  for (size_t i = 0; i < results.size(); ++i) {
    const OptimizeResult& r = results[i];
    if (r.status != SolveStatus::kConverged) continue;
    const sim::ReplayOptions replay_options;
    replays[i] = sim::Replay(*model, r.problem, r.z, replay_options);
    const nlohmann::json j = ReplayJson(*replays[i], replay_options, r.features.label, r.problem,
                                        MakeProvenance(command_line, OptionsJson(r.problem, r.options)));
    WriteFileAtomically((fs::path(args.out_dir) / gaits[i].name).string() + ".replay.json", j.dump(1) + "\n");
    std::cout << gaits[i].name << ":\n";
    PrintReplay(*replays[i], std::cout);
  }

  stage(3, "rendering videos and stills");
  render::VideoOptions video;
  video.width = args.width;
  video.height = args.height;
  video.fps = args.fps;
  video.steps = args.video_steps;
  for (size_t i = 0; i < results.size(); ++i) {
    const OptimizeResult& r = results[i];
    if (r.status != SolveStatus::kConverged) continue;
    const std::string base = (fs::path(args.out_dir) / gaits[i].name).string();
    const render::Caption caption = CaptionOf(GaitLabelName(r.features.label), r.problem, r.trajectory.cost,
                                              r.cost_extrapolated, r.cost_extrapolated_quadratic);
    video.progress = FrameProgress(base + ".mp4");
    try {
      const int frames = render::RenderVideo(*model, r.problem, r.z, caption, video, base + ".mp4");
      render::StillOptions still;
      still.width = std::min(2 * args.width, 1280);
      still.height = args.height;
      render::RenderStill(*model, r.problem, r.z, caption, still, base + ".png");
      std::cout << base << ".mp4: " << frames << " frames; " << base << ".png\n";
    } catch (const std::runtime_error& e) {
      throw UsageError(e.what());
    }
  }

  stage(4, "the Fig. 2 force and length profiles");
  const auto path = [&](const std::string& name) { return (fs::path(args.out_dir) / name).string(); };
  const std::string fig2 = DataPath("scripts/fig2_profiles.py");
  if (RunProgram({GAITOPT_PYTHON, fig2, "--", path("fig2_profiles.png"), path("walking.json"),
                  path("impulsive_running.json"), path("pendular_running.json")}) != 0)
    throw std::runtime_error("the Fig. 2 script " + fig2 + " failed");

  stage(5, args.map ? "the coarse gait map, Fig. 3 and Fig. 4" : "the map is skipped (--no-map)");
  nlohmann::json map_summary;
  if (args.map) {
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
    map.out_dir = path("map");
    const int map_status = RunMap(map, command_line);
    if (map_status != kExitOk) return map_status;
    std::ifstream in(path("map/summary.json"));
    in >> map_summary;
  }

  stage(6, "writing the report");
  std::ostringstream md;
  md << "# gaitopt run\n\n"
     << "Srinivasan & Ruina (Nature 2006): least-work gaits of a point mass on a massless leg. Units m = g = "
        "l_max = 1.\n\n"
     << "Command: `" << command_line << "`; git revision `" << GAITOPT_GIT_REVISION
     << "`; versions: " << LibraryVersions().dump() << "\n\n"
     << "Solver: " << SolverName(options)
     << (options.solver ? " (IPOPT on the sparse multiple-shooting form; SLSQP where it fell back)"
                        : " (NLopt SLSQP on the paper's single shooting)")
     << "\n\n"
     << "## The gaits\n\n"
     << "The walk, the pendular run and the impulsive run at one point well inside each region of the "
        "paper's "
        "Fig. 3";
  if (args.slope != 0) md << ", on the slope G = " << args.slope << " rad";
  if (args.slope_gaits != 0) {
    md << "; and the walk at the same (V, D) uphill and downhill, G = ±" << std::abs(args.slope_gaits)
       << " rad (docs/collisional.md, \"On a slope\"): on a slope the leg's net work per step is D sin G "
          "(S2a), "
          "and downhill the walk may need no positive work at all (S17)";
  }
  const bool weighted = args.work_weights != std::vector<double>{1, 0};
  md << ".\n\n"
     << "| gait (V, D) | found | status | C at the finest N | the answer (± its estimated error) | analytic "
        "optimum | answer vs optimum | net leg work per step (D sin G) |"
     << (weighted ? " C_w (the answer's fit) |" : "")
     << " MuJoCo C | periodicity residual | Floquet multipliers (first: free position) | video | still | "
        "files |\n"
     << "|---|---|---|---|---|---|---|---|" << (weighted ? "---|" : "") << "---|---|---|---|---|---|\n";
  const auto fmt = [](const char* f, double v) {
    char out[64];
    std::snprintf(out, sizeof out, f, v);
    return std::string(out);
  };
  for (size_t i = 0; i < results.size(); ++i) {
    const OptimizeResult& r = results[i];
    const GaitProblem& p = r.problem;
    // The analytic optimum, on level ground (S1-F3) or on the slope (S3-S18).
    double optimal_cost = 0;
    GaitLabel optimal = GaitLabel::kOther;
    if (p.slope == 0) {
      const CollisionalGaits a = Collisional(p.speed, p.step_length);
      optimal_cost = a.optimal_cost;
      optimal = a.optimal;
    } else {
      const SlopeCollisionalGaits a = CollisionalOnSlope(p.speed, p.step_length, p.slope);
      optimal_cost = a.optimal_cost;
      optimal = a.optimal;
    }
    const bool ok = r.status == SolveStatus::kConverged;
    std::string mu = "–";
    if (replays[i]) {
      mu.clear();
      for (const auto& m : replays[i]->floquet_multipliers)
        mu += (mu.empty() ? "" : ", ") + fmt("%.3g", std::abs(m));
    }
    // The answer as `optimize` prints it (AnswerCost): the quadratic C∞ where three grids converged.
    const CostAnswer answer = AnswerCost(r);
    std::string answer_cell = "–", versus = "–", net_work = "–", weighted_cell = "–";
    if (ok) {
      answer_cell = fmt("%.6f", answer.value);
      if (answer.estimated_error) answer_cell += fmt(" ± %.1e", *answer.estimated_error);
      answer_cell += std::string(" (") + answer.source + ")";
      versus = fmt("%+.1e", (answer.value - optimal_cost) / CostErrorScale(optimal_cost, p.slope));
      // Rounding leaves |W+ + W-| ~ 1e-17 on level ground: shown as 0, not as -0.000000.
      const double net = r.trajectory.positive_work + r.trajectory.negative_work;
      net_work =
          fmt("%.6f", std::abs(net) < 5e-7 ? 0.0 : net) + fmt(" (%.6f)", p.step_length * std::sin(p.slope));
      weighted_cell = fmt("%.6f", AnswerCost(r.trajectory.cost_weighted, r.cost_weighted_extrapolated,
                                             r.cost_weighted_extrapolated_quadratic)
                                      .value);
    }
    const std::string& name = gaits[i].name;
    std::string where = fmt("%g", p.speed) + ", " + fmt("%g", p.step_length);
    if (p.slope != 0) where += ", G = " + fmt("%+g", p.slope);
    md << "| " << name << " (" << where << ") | " << (ok ? GaitLabelName(r.features.label) : "–") << " | "
       << SolveStatusName(r.status) << " | "
       << (ok ? fmt("%.6f", r.trajectory.cost) + " (N = " + std::to_string(p.intervals) + ")" : "–") << " | "
       << answer_cell << " | " << fmt("%.6f", optimal_cost) << " (" << GaitLabelName(optimal) << ") | "
       << versus << " | " << net_work << " | " << (weighted ? weighted_cell + " | " : "")
       << (replays[i] ? fmt("%.6f", replays[i]->cost_mujoco) : "–") << " | "
       << (replays[i] ? fmt("%.1e", replays[i]->periodicity_residual) : "–") << " | " << mu << " | "
       << (ok ? "[mp4](" + name + ".mp4)" : "–") << " | " << (ok ? "![](" + name + ".png)" : "–")
       << " | [gait](" << name << ".json), [replay](" << name << ".replay.json) |\n";
  }
  md << "\n## Figures\n\n![Fig. 2: force and leg length](fig2_profiles.png)\n\n";
  if (args.map) {
    const int compared = map_summary.value("cost_cells_compared", 0);
    char costs[160] = "extrapolated costs not compared (that needs three grids)";
    if (compared > 0) {
      std::snprintf(
          costs, sizeof costs,
          "quadratic C∞ within 1e-3 of the analytic optimum on %d of %d walking and pendular cells, "
          "worst %.2g",
          map_summary.value("cost_cells_within_1e-3_quadratic", 0), compared,
          map_summary.value("worst_relative_cost_error_quadratic", 0.0));
    }
    char buf[512];
    std::snprintf(buf, sizeof buf,
                  "Map (%s × %s): %d cells, optimised labels agree with the analytic labels on %.1f%%; %s. "
                  "Data: [map.csv](map/map.csv), [boundaries.csv](map/boundaries.csv), "
                  "[summary.json](map/summary.json).\n\n",
                  args.map_speeds.c_str(), args.map_steps.c_str(), map_summary.value("cells", 0),
                  100 * map_summary.value("label_agreement", 0.0), costs);
    md << buf
       << "![Fig. 3: gait map](map/fig3_map.png)\n\n![Fig. 4: cost against speed](map/fig4_costs.png)\n";
  }
  WriteFileAtomically(path("report.md"), md.str());
  std::cout << "report: " << path("report.md") << "\n";
  return status;
}

}  // namespace gaitopt::cli
