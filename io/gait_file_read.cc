// Reading a gait file back: every field typed and checked, the trajectory recomputed from the
// decision vector, and every stored number that is a function of it rechecked (docs/gait-file.md).
#include <algorithm>
#include <cmath>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "io/gait_file.h"
#include "io/json_fields.h"
#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {
namespace {

using nlohmann::json;
using namespace json_fields;

// The problem: V, D, G and the `problem` object, with the defaults of files older than a key.
void ReadProblem(const json& j, GaitFile& g) {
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
  // Absent in files written before the swing cost: the paper's, none.
  if (problem.contains("swing_cost")) {
    const std::vector<double> swing = Numbers(problem, "swing_cost", "problem.", 2);
    g.problem.swing_cost = swing[0];
    g.problem.swing_exponent = swing[1];
  }
  // Only in files of a free-step solve: D's bounds; 'step' is the D it found.
  if (problem.contains("free_step")) {
    const std::vector<double> bounds = Numbers(problem, "free_step", "problem.", 2);
    g.problem.free_step = true;
    g.problem.step_min = bounds[0];
    g.problem.step_max = bounds[1];
  }
  // Only in files of a series tendon: its stiffness k; absent, the rigid leg (k = infinity).
  if (problem.contains("tendon_stiffness"))
    g.problem.tendon_stiffness = Number(problem, "tendon_stiffness", "problem.");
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
}

// The labels, the costs and their fits, the decision vector.
void ReadResult(const json& j, GaitFile& g) {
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
}

void ReadSegmentStarts(const json& j, GaitFile& g) {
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
}

void CheckKnots(const json& j, GaitFile& g) {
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
}

void CheckRecomputedNumbers(const json& j, const GaitFile& g) {
  const GaitTrajectory& t = g.trajectory;
  const json& k = j.at("knots");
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
  // Only in files of a series tendon.
  if (j.contains("muscle_positive_work"))
    CheckRecomputed("muscle_positive_work", Number(j, "muscle_positive_work"), t.muscle_positive_work);
  if (j.contains("muscle_negative_work"))
    CheckRecomputed("muscle_negative_work", Number(j, "muscle_negative_work"), t.muscle_negative_work);
  // Absent in files written before the work weights.
  if (j.contains("cost_negative"))
    CheckRecomputed("cost_negative", Number(j, "cost_negative"), t.cost_negative);
  if (j.contains("cost_weighted"))
    CheckRecomputed("cost_weighted", Number(j, "cost_weighted"), t.cost_weighted);
  // Absent in files written before the swing cost.
  const double swing = g.problem.swing_cost_per_distance();
  if (j.contains("cost_swing")) CheckRecomputed("cost_swing", Number(j, "cost_swing"), swing);
  if (j.contains("objective")) CheckRecomputed("objective", Number(j, "objective"), t.cost_weighted + swing);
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
}

// The solves and each grid's solution; the extrapolations recomputed from the grids' costs.
void ReadGridSolutions(const json& j, GaitFile& g) {
  const GaitTrajectory& t = g.trajectory;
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
}

}  // namespace

GaitFile GaitFileFromJson(const json& j) {
  if (!j.is_object()) Fail("top level is not a JSON object");
  const std::string schema = String(j, "schema");
  if (schema != kGaitSchema) Fail("schema '" + schema + "' is not the supported '" + kGaitSchema + "'");
  GaitFile g;
  ReadProblem(j, g);
  ReadResult(j, g);
  ReadSegmentStarts(j, g);
  CheckKnots(j, g);
  CheckRecomputedNumbers(j, g);
  ReadGridSolutions(j, g);
  const json& provenance = Field(j, "provenance", "");
  if (!provenance.is_object()) Fail("field 'provenance' is not an object");
  g.provenance = provenance;
  return g;
}

}  // namespace gaitopt
