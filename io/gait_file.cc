#include "io/gait_file.h"
#include "optimize/optimize.h"
#include "model/trajectory.h"
#include "analytic/collisional.h"

#include <unistd.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>

namespace gaitopt {
namespace {

using nlohmann::json;

// Stored knots must match the trajectory recomputed from z to this (absolute) tolerance.
constexpr double kKnotTolerance = 1e-9;
// Stored numbers that are functions of z (cost, work, stance time, features, the extrapolations
// of the grids' costs) must match their recomputation to this relative tolerance: the
// integration runs at 1e-12 per interval, so a rebuild moves them by far less, and an edit of a
// printed digit (the 6 digits of the CLI) by far more.
constexpr double kRecomputedTolerance = 1e-9;

json OptionalNumber(const std::optional<double>& v) {
  return v ? json(*v) : json(nullptr);
}

[[noreturn]] void Fail(const std::string& what) {
  throw std::runtime_error("gait file: " + what);
}

const json& Field(const json& object, const char* key, const std::string& where) {
  if (!object.is_object() || !object.contains(key)) Fail("missing field '" + where + key + "'");
  return object.at(key);
}

double Number(const json& object, const char* key, const std::string& where = "") {
  const json& v = Field(object, key, where);
  if (!v.is_number()) Fail("field '" + where + key + "' is not a number");
  const double d = v.get<double>();
  if (!std::isfinite(d)) Fail("field '" + where + key + "' is not finite");
  return d;
}

std::optional<double> OptionalNumberField(const json& object, const char* key) {
  const json& v = Field(object, key, "");
  if (v.is_null()) return std::nullopt;
  return Number(object, key);
}

std::string String(const json& object, const char* key, const std::string& where = "") {
  const json& v = Field(object, key, where);
  if (!v.is_string()) Fail("field '" + where + key + "' is not a string");
  return v.get<std::string>();
}

std::vector<double> Numbers(const json& object, const char* key, const std::string& where, size_t size) {
  const json& v = Field(object, key, where);
  if (!v.is_array() || v.size() != size) {
    Fail("field '" + where + key + "' is not an array of " + std::to_string(size) + " numbers");
  }
  std::vector<double> out;
  for (const json& e : v) {
    if (!e.is_number() || !std::isfinite(e.get<double>()))
      Fail("field '" + where + key + "' has a non-finite entry");
    out.push_back(e.get<double>());
  }
  return out;
}

std::string Printed(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.17g", v);
  return buf;
}

// Refuses a stored number that differs from its recomputation by more than kRecomputedTolerance
// relative to the larger of the two, or by more than kRecomputedFloor where both are near zero
// (a walk's flight fraction, an arc-free pendular fraction), which a rebuild moves by rounding.
constexpr double kRecomputedFloor = 1e-12;
void CheckRecomputed(const std::string& field, double stored, double recomputed) {
  if (std::abs(stored - recomputed) >
      std::max(kRecomputedFloor, kRecomputedTolerance * std::max(std::abs(stored), std::abs(recomputed)))) {
    Fail("field '" + field + "' = " + Printed(stored) + " does not match " + Printed(recomputed) +
         " recomputed from 'decision' (relative tolerance 1e-9)");
  }
}
void CheckRecomputed(const std::string& field, const std::optional<double>& stored,
                     const std::optional<double>& recomputed) {
  if (stored.has_value() != recomputed.has_value()) {
    Fail("field '" + field + "' = " + (stored ? Printed(*stored) : "null") + " does not match " +
         (recomputed ? Printed(*recomputed) : "null") + " recomputed from 'grid_solutions'");
  }
  if (stored) CheckRecomputed(field, *stored, *recomputed);
}

json StateJson(const MassState& s) {
  return {{"x", s.x}, {"y", s.y}, {"xdot", s.xdot}, {"ydot", s.ydot}};
}

}  // namespace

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
    // The key of files before the second solver, kept for the scripts that read it.
    if (r.solver == "slsqp") solve["nlopt_result"] = r.solver_result;
    g.solves.push_back(std::move(solve));
  }
  for (size_t k = 0; k < result.best_per_grid.size(); ++k) {
    if (result.best_per_grid[k] < 0) continue;
    const SolveRecord& r = result.solves[result.best_per_grid[k]];
    GaitProblem p = result.problem;
    p.intervals = r.intervals;
    const GaitTrajectory t = EvaluateGait(p, r.z, r.segment_starts);
    g.grid_solutions.push_back({{"knots", r.intervals},
                                {"cost", t.cost},
                                {"stance_time", t.stance_time},
                                {"flight_time", t.flight_time},
                                {"t", t.time},
                                {"F", t.leg_force},
                                {"leg_length", t.leg_length},
                                {"leg_speed", t.leg_speed}});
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
  json walking = nullptr;
  try {
    if (p.slope == 0) {
      const CollisionalWalk walk = InvertedPendulumWalk(p.speed, p.step_length);
      walking = {{"cost", walk.cost}, {"feasible", walk.feasible}, {"pushoff_speed", walk.pushoff_speed}};
    } else {
      const SlopeWalk walk = InvertedPendulumWalkOnSlope(p.speed, p.step_length, p.slope);
      walking = {{"cost", walk.cost}, {"feasible", walk.feasible}, {"pushoff_speed", walk.pushoff_speed}};
    }
  } catch (const std::invalid_argument&) {
  }
  const double running = p.slope == 0 ? ImpulsiveRunCost(p.speed, p.step_length)
                                      : ImpulsiveRunOnSlope(p.speed, p.step_length, p.slope).cost;
  const json analytic = {{"walking", walking}, {"impulsive_running", {{"cost", running}}}};
  return {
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
        {"work_weights", {p.positive_work_weight, p.negative_work_weight}}}},
      {"decision", std::vector<double>(g.decision.data(), g.decision.data() + g.decision.size())},
      {"segment_starts", segment_starts},
      {"knots", knots},
      {"takeoff", StateJson(t.takeoff)},
      {"touchdown_next", StateJson(t.touchdown_next)},
      {"solves", g.solves},
      {"grid_solutions", g.grid_solutions},
      {"provenance", g.provenance},
  };
}

GaitFile GaitFileFromJson(const json& j) {
  if (!j.is_object()) Fail("top level is not a JSON object");
  const std::string schema = String(j, "schema");
  if (schema != kGaitSchema) Fail("schema '" + schema + "' is not the supported '" + kGaitSchema + "'");
  GaitFile g;
  g.problem.speed = Number(j, "speed");
  g.problem.step_length = Number(j, "step");
  // Absent in files written before slopes, which were all on level ground.
  g.problem.slope = j.contains("slope") ? Number(j, "slope") : 0.0;
  const json& problem = Field(j, "problem", "");
  const double knots = Number(problem, "knots", "problem.");
  if (knots != std::floor(knots) || knots < 2 || knots > 1e6)
    Fail("field 'problem.knots' is not an integer >= 2");
  g.problem.intervals = static_cast<int>(knots);
  g.problem.force_max = Number(problem, "force_max", "problem.");
  g.problem.force_min = Number(problem, "force_min", "problem.");
  g.problem.min_stance = Number(problem, "min_stance", "problem.");
  g.problem.smoothing = Number(problem, "smoothing", "problem.");
  // Absent in files written before the speed factor, whose smoothing had none.
  g.problem.smoothing_speed =
      problem.contains("smoothing_speed") ? Number(problem, "smoothing_speed", "problem.") : 0.0;
  // Absent in files written before the work weights: the paper's (1, 0).
  if (problem.contains("work_weights")) {
    const std::vector<double> b = Numbers(problem, "work_weights", "problem.", 2);
    g.problem.positive_work_weight = b[0];
    g.problem.negative_work_weight = b[1];
  }
  // Absent in files written before the end refinement, whose grid was the paper's even one.
  if (problem.contains("end_refinement")) {
    const double m = Number(problem, "end_refinement", "problem.");
    if (m != std::floor(m) || m < 0 || m > 10)
      Fail("field 'problem.end_refinement' is not an integer in 0..10");
    g.problem.end_refinement = static_cast<int>(m);
  }
  try {
    ValidateProblem(g.problem);
  } catch (const std::invalid_argument& e) {
    Fail(e.what());
  }
  const auto gait = ParseGaitLabel(String(j, "gait"));
  if (!gait) Fail("field 'gait' is not one of walking, impulsive_running, pendular_running, other");
  g.gait = *gait;
  const auto status = ParseSolveStatus(String(j, "status"));
  if (!status) Fail("field 'status' is not one of converged, infeasible, failed");
  g.status = *status;
  g.cost = Number(j, "cost");
  g.cost_extrapolated = OptionalNumberField(j, "cost_extrapolated");
  g.cost_extrapolated_quadratic = OptionalNumberField(j, "cost_extrapolated_quadratic");
  if (j.contains("observed_order")) g.observed_order = OptionalNumberField(j, "observed_order");
  // Absent in files written before the work weights, whose cost was the paper's C: C's own fits.
  g.cost_weighted_extrapolated = j.contains("cost_weighted_extrapolated")
                                     ? OptionalNumberField(j, "cost_weighted_extrapolated")
                                     : g.cost_extrapolated;
  g.cost_weighted_extrapolated_quadratic =
      j.contains("cost_weighted_extrapolated_quadratic")
          ? OptionalNumberField(j, "cost_weighted_extrapolated_quadratic")
          : g.cost_extrapolated_quadratic;
  g.max_violation = Number(j, "max_violation");
  const std::vector<double> z = Numbers(j, "decision", "", DecisionLayout::size(g.problem.intervals));
  g.decision = Eigen::Map<const Eigen::VectorXd>(z.data(), z.size());
  const double stance_time = g.decision[DecisionLayout::stance_time(g.problem.intervals)];
  if (!(stance_time > 0 && stance_time <= g.problem.step_time() * (1 + 1e-12))) {
    Fail("stance time in 'decision' is not in (0, D/V]");
  }

  // Absent in files written before segment starts existed: none.
  if (j.contains("segment_starts")) {
    const json& starts = j["segment_starts"];
    if (!starts.is_array()) Fail("field 'segment_starts' is not an array");
    const int segments = static_cast<int>(starts.size()) + 1;
    if (g.problem.intervals % segments != 0)
      Fail("field 'segment_starts' does not split N = " + std::to_string(g.problem.intervals) +
           " into equal segments");
    for (size_t i = 0; i < starts.size(); ++i) {
      const std::string where = "segment_starts[" + std::to_string(i) + "].";
      g.segment_starts.push_back({Number(starts[i], "x", where), Number(starts[i], "y", where),
                                  Number(starts[i], "xdot", where), Number(starts[i], "ydot", where)});
    }
  }

  // The trajectory is a function of z (and its segment starts): recompute it, and insist that the
  // stored knots agree.
  g.trajectory = EvaluateGait(g.problem, g.decision, g.segment_starts);
  g.features = ClassifyGait(g.problem, g.trajectory);
  const json& k = Field(j, "knots", "");
  const size_t n = g.problem.intervals + 1;
  const auto check = [&](const char* key, const auto& value_of) {
    const std::vector<double> stored = Numbers(k, key, "knots.", n);
    for (size_t i = 0; i < n; ++i) {
      if (std::abs(stored[i] - value_of(i)) > kKnotTolerance * (1.0 + std::abs(stored[i]))) {
        Fail("knots." + std::string(key) + "[" + std::to_string(i) +
             "] does not match the trajectory of 'decision'");
      }
    }
  };
  const GaitTrajectory& t = g.trajectory;
  check("t", [&](size_t i) { return t.time[i]; });
  check("x", [&](size_t i) { return t.knots[i].x; });
  check("y", [&](size_t i) { return t.knots[i].y; });
  check("xdot", [&](size_t i) { return t.knots[i].xdot; });
  check("ydot", [&](size_t i) { return t.knots[i].ydot; });
  check("F", [&](size_t i) { return t.leg_force[i]; });
  check("leg_length", [&](size_t i) { return t.leg_length[i]; });
  if (std::abs(Number(k, "flight_time", "knots.") - t.flight_time) > kKnotTolerance) {
    Fail("knots.flight_time does not match D/V - tau_s");
  }
  // Every number a later stage shows (the cost in the video, the label, the features) is
  // recomputed and must agree: an edited number is refused, not shown.
  CheckRecomputed("cost", g.cost, t.cost);
  if (k.contains("stance_time"))
    CheckRecomputed("knots.stance_time", Number(k, "stance_time", "knots."), t.stance_time);
  // Absent in files written before they existed.
  if (j.contains("positive_work"))
    CheckRecomputed("positive_work", Number(j, "positive_work"), t.positive_work);
  if (j.contains("negative_work"))
    CheckRecomputed("negative_work", Number(j, "negative_work"), t.negative_work);
  // Absent in files written before the work weights.
  if (j.contains("cost_negative"))
    CheckRecomputed("cost_negative", Number(j, "cost_negative"), t.cost_negative);
  if (j.contains("cost_weighted"))
    CheckRecomputed("cost_weighted", Number(j, "cost_weighted"), t.cost_weighted);
  if (j.contains("features")) {
    const json& f = j["features"];
    CheckRecomputed("features.flight_fraction", Number(f, "flight_fraction", "features."),
                    g.features.flight_fraction);
    CheckRecomputed("features.stance_fraction", Number(f, "stance_fraction", "features."),
                    g.features.stance_fraction);
    CheckRecomputed("features.pendular_fraction", Number(f, "pendular_fraction", "features."),
                    g.features.pendular_fraction);
    CheckRecomputed("features.peak_force", Number(f, "peak_force", "features."), g.features.peak_force);
    const double pulses = Number(f, "force_pulses", "features.");
    if (pulses != g.features.force_pulses) {
      Fail("field 'features.force_pulses' = " + Printed(pulses) + " does not match " +
           std::to_string(g.features.force_pulses) + " recomputed from 'decision'");
    }
  }
  if (g.gait != g.features.label) {
    Fail("field 'gait' = '" + std::string(GaitLabelName(g.gait)) + "' does not match '" +
         GaitLabelName(g.features.label) + "' recomputed from 'decision'");
  }
  const json& solves = Field(j, "solves", "");
  if (!solves.is_array()) Fail("field 'solves' is not an array");
  g.solves = solves;
  if (j.contains("grid_solutions")) {
    if (!j["grid_solutions"].is_array()) Fail("field 'grid_solutions' is not an array");
    g.grid_solutions = j["grid_solutions"];
    // The extrapolations are Richardson fits through the best cost of each converged grid
    // (Optimize): recompute them from those costs, the finest of which is the gait's own. Files
    // without grid_solutions (older ones) keep theirs unchecked.
    std::vector<double> sizes, costs;
    for (size_t i = 0; i < g.grid_solutions.size(); ++i) {
      const std::string where = "grid_solutions[" + std::to_string(i) + "].";
      const double knots_i = Number(g.grid_solutions[i], "knots", where);
      if (knots_i != std::floor(knots_i) || knots_i < std::max(2, 2 * g.problem.end_refinement) ||
          knots_i > g.problem.intervals ||
          (i > 0 && knots_i <= g.grid_solutions[i - 1]["knots"].get<double>()))
        Fail("field '" + where + "knots' is not an increasing grid size up to 'problem.knots'");
      GaitProblem grid = g.problem;
      grid.intervals = static_cast<int>(knots_i);
      sizes.push_back(grid.grid_size());
      costs.push_back(Number(g.grid_solutions[i], "cost", where));
    }
    const bool finest =
        !costs.empty() && g.grid_solutions.back()["knots"].get<double>() == g.problem.intervals;
    if (finest)
      CheckRecomputed("grid_solutions[" + std::to_string(costs.size() - 1) + "].cost", costs.back(), t.cost);
    const bool fits = finest && g.status == SolveStatus::kConverged;
    std::optional<double> linear, quadratic, order;
    if (fits && costs.size() >= 2) linear = ExtrapolateCost(sizes, costs, 1);
    if (fits && costs.size() >= 3) {
      quadratic = ExtrapolateCost(sizes, costs, 2);
      order = ObservedOrder(sizes, costs);
    }
    CheckRecomputed("cost_extrapolated", g.cost_extrapolated, linear);
    CheckRecomputed("cost_extrapolated_quadratic", g.cost_extrapolated_quadratic, quadratic);
    if (j.contains("observed_order")) CheckRecomputed("observed_order", g.observed_order, order);
  }
  const json& provenance = Field(j, "provenance", "");
  if (!provenance.is_object()) Fail("field 'provenance' is not an object");
  g.provenance = provenance;
  return g;
}

GaitFile ReadGaitFile(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error(path + ": cannot open gait file");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw std::runtime_error(path + ": not valid JSON (" + std::string(e.what()) + ")");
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
