#include "io/gait_file.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "analytic/collisional.h"
#include "io/json_fields.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {

using nlohmann::json;
using namespace json_fields;

GaitFile MakeGaitFile(const OptimizeResult& result, json provenance) {
  GaitFile g;
  g.problem = result.problem;
  g.gait = result.features.label;
  g.status = result.status;
  g.decision = result.z;
  g.segment_starts = result.segment_starts;
  g.cost = result.trajectory.cost;
  g.cost_extrapolated = result.cost_extrapolated;
  g.cost_extrapolated_quadratic = result.cost_extrapolated_quadratic;
  g.observed_order = result.observed_order;
  g.cost_weighted_extrapolated = result.cost_weighted_extrapolated;
  g.cost_weighted_extrapolated_quadratic = result.cost_weighted_extrapolated_quadratic;
  g.max_violation = result.max_violation;
  g.trajectory = result.trajectory;
  g.features = result.features;
  for (const SolveRecord& r : result.solves) {
    json solve = {{"knots", r.intervals},
                  {"shooting_segments", r.segments},
                  {"start", StartKindName(r.start)},
                  {"start_index", r.start_index},
                  {"status", SolveStatusName(r.status)},
                  {"solver", r.solver},
                  {"solver_result", r.solver_result},
                  {"cost", r.cost},
                  {"smoothed_cost", r.smoothed_cost},
                  {"violation", r.max_violation},
                  {"iterations", r.evaluations},
                  {"seconds", r.seconds}};
    // With the free step each solve found its own D, and ranks by the objective.
    if (result.problem.free_step) {
      solve["step"] = r.step_length;
      solve["objective"] = r.objective;
    }
    // The key of files before the second solver, kept for the scripts that read it.
    if (r.solver == "slsqp") solve["nlopt_result"] = r.solver_result;
    g.solves.push_back(std::move(solve));
  }
  for (size_t k = 0; k < result.best_per_grid.size(); ++k) {
    if (result.best_per_grid[k] < 0) continue;
    const SolveRecord& r = result.solves[result.best_per_grid[k]];
    GaitProblem p = result.problem;
    p.intervals = r.intervals;
    if (r.step_length > 0) p.step_length = r.step_length;
    const GaitTrajectory t = EvaluateGait(p, r.z, r.segment_starts);
    g.grid_solutions.push_back({{"knots", r.intervals},
                                {"cost", t.cost},
                                {"stance_time", t.stance_time},
                                {"flight_time", t.flight_time},
                                {"t", t.time},
                                {"F", t.leg_force},
                                {"leg_length", t.leg_length},
                                {"leg_speed", t.leg_speed}});
    if (p.free_step) {
      g.grid_solutions.back()["step"] = p.step_length;
      g.grid_solutions.back()["objective"] = t.cost_weighted + p.swing_cost_per_distance();
    }
  }
  g.provenance = std::move(provenance);
  return g;
}

json GaitFileToJson(const GaitFile& g) {
  const GaitProblem& p = g.problem;
  const GaitTrajectory& t = g.trajectory;
  json knots = {{"t", t.time}, {"F", t.leg_force}, {"leg_length", t.leg_length}, {"leg_speed", t.leg_speed}};
  for (const char* key : {"x", "y", "xdot", "ydot"}) knots[key] = json::array();
  for (const MassState& s : t.knots) {
    knots["x"].push_back(s.x);
    knots["y"].push_back(s.y);
    knots["xdot"].push_back(s.xdot);
    knots["ydot"].push_back(s.ydot);
  }
  json segment_starts = json::array();
  for (const MassState& s : g.segment_starts) segment_starts.push_back(StateJson(s));
  knots["stance_time"] = t.stance_time;
  knots["flight_time"] = t.flight_time;
  // The closed-form walk exists for V above about D/30 (docs/collisional.md, W3); null below. On a
  // slope, the slope's walk and run (S3-S15).
  const WalkAndRun gaits = AnalyticWalkAndRun(p.speed, p.step_length, p.slope);
  json walking = nullptr;
  if (gaits.walking) {
    const CollisionalWalk& walk = *gaits.walking;
    walking = {{"cost", walk.cost}, {"feasible", walk.feasible}, {"pushoff_speed", walk.pushoff_speed}};
  }
  const double running = gaits.impulsive_running;
  const json analytic = {{"walking", walking}, {"impulsive_running", {{"cost", running}}}};
  json out = {
      {"schema", kGaitSchema},
      {"speed", p.speed},
      {"step", p.step_length},
      {"slope", p.slope},
      {"gait", GaitLabelName(g.gait)},
      {"status", SolveStatusName(g.status)},
      {"cost", g.cost},
      {"cost_extrapolated", OptionalNumber(g.cost_extrapolated)},
      {"cost_extrapolated_quadratic", OptionalNumber(g.cost_extrapolated_quadratic)},
      {"observed_order", OptionalNumber(g.observed_order)},
      {"cost_negative", t.cost_negative},
      {"cost_weighted", t.cost_weighted},
      {"cost_weighted_extrapolated", OptionalNumber(g.cost_weighted_extrapolated)},
      {"cost_weighted_extrapolated_quadratic", OptionalNumber(g.cost_weighted_extrapolated_quadratic)},
      // The swing cost of (V, D) and the whole objective C_w + C_swing (docs/swing-cost.md).
      {"cost_swing", p.swing_cost_per_distance()},
      {"objective", t.cost_weighted + p.swing_cost_per_distance()},
      {"max_violation", g.max_violation},
      {"positive_work", t.positive_work},
      {"negative_work", t.negative_work},
      {"analytic", analytic},
      {"features",
       {{"flight_fraction", g.features.flight_fraction},
        {"stance_fraction", g.features.stance_fraction},
        {"pendular_fraction", g.features.pendular_fraction},
        {"peak_force", g.features.peak_force},
        {"force_pulses", g.features.force_pulses}}},
      {"problem",
       {{"knots", p.intervals},
        {"force_max", p.force_max},
        {"force_min", p.force_min},
        {"min_stance", p.min_stance},
        {"smoothing", p.smoothing},
        {"smoothing_speed", p.smoothing_speed},
        {"end_refinement", p.end_refinement},
        {"work_weights", {p.positive_work_weight, p.negative_work_weight}},
        {"swing_cost", {p.swing_cost, p.swing_exponent}}}},
      {"decision", std::vector<double>(g.decision.data(), g.decision.data() + g.decision.size())},
      {"segment_starts", segment_starts},
      {"knots", knots},
      {"takeoff", StateJson(t.takeoff)},
      {"touchdown_next", StateJson(t.touchdown_next)},
      {"solves", g.solves},
      {"grid_solutions", g.grid_solutions},
      {"provenance", g.provenance},
  };
  // D was the solve's, in these bounds; "step" is the D it found (docs/swing-cost.md).
  if (p.free_step) out["problem"]["free_step"] = {p.step_min, p.step_max};
  // Only with a series tendon (JSON has no infinity; absent is the rigid leg): its stiffness and the
  // muscle's works, of which "cost" is the positive part (docs/transcription.md, T13).
  if (!p.rigid_tendon()) {
    out["problem"]["tendon_stiffness"] = p.tendon_stiffness;
    out["muscle_positive_work"] = t.muscle_positive_work;
    out["muscle_negative_work"] = t.muscle_negative_work;
  }
  return out;
}

GaitFile ReadGaitFile(const std::string& path) {
  // A directory opens as a stream on Linux and fails only when read, with the C++ library's words.
  std::error_code error;
  if (std::filesystem::is_directory(path, error))
    throw std::runtime_error(path + ": is a directory, not a gait file");
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open gait file");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON (" + std::string(e.what()) + ")");
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": cannot read the gait file (" + std::string(e.what()) + ")");
  }
  try {
    return GaitFileFromJson(j);
  } catch (const std::exception& e) {
    throw std::runtime_error(path + ": " + e.what());
  }
}

void WriteFileAtomically(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp." + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw std::runtime_error(path + ": cannot write (directory missing or not writable)");
    out << content;
    out.flush();
    if (!out) {
      out.close();
      std::remove(tmp.c_str());
      throw std::runtime_error(path + ": write failed");
    }
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw std::runtime_error(path + ": cannot rename the temporary file into place");
  }
}

}  // namespace gaitopt
