// What the subcommands that replay a gait in MuJoCo write and print, and how they load the model
// and read a gait file.
#include <cmath>
#include <complex>
#include <cstdio>
#include <memory>
#include <stdexcept>

#include "app/commands.h"
#include "app/internal.h"
#include "app/resources.h"

namespace gaitopt::cli {
namespace {

nlohmann::json StateJson(const MassState& s) {
  return {{"x", s.x}, {"y", s.y}, {"xdot", s.xdot}, {"ydot", s.ydot}};
}

}  // namespace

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
    // Only with a series tendon (T13): the muscle's works, of which "cost" is the positive part.
    if (!std::isinf(r.tendon_stiffness)) {
      steps.back()["muscle_positive_work"] = s.muscle_positive_work;
      steps.back()["muscle_negative_work"] = s.muscle_negative_work;
    }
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
  if (!std::isinf(r.tendon_stiffness)) {
    const sim::StepReport& first = r.steps.front();
    out("  muscle work           %.9f, %.9f  (positive, negative, tendon k = %g; net off the leg's by %.2g)",
        first.muscle_positive_work, first.muscle_negative_work, r.tendon_stiffness,
        r.muscle_net_work_residual);
  }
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

std::unique_ptr<sim::Model> LoadModel(const std::string& path) {
  try {
    return std::make_unique<sim::Model>(path.empty() ? DataPath("models/point_mass_leg.xml") : path);
  } catch (const std::runtime_error& e) {
    // --model names the user's file; the shipped one missing or refused is the installation's fault.
    if (path.empty()) throw EnvironmentError(e.what());
    throw UsageError(e.what());
  }
}

}  // namespace gaitopt::cli
