// gaitopt collisional: the analytic costs of every collisional gait at (V, D, G), as JSON.
#include <algorithm>
#include <cmath>
#include <initializer_list>
#include <iostream>
#include <optional>
#include <stdexcept>
#include <string>
#include <utility>

#include "app/commands.h"
#include "app/internal.h"
#include "app/ranges.h"

namespace gaitopt::cli {
namespace {

// One shape for `collisional` on level ground and on a slope (docs/commands.md, "collisional"):
// the same top-level keys and the same keys inside each gait, a value the gait does not have on
// this ground null (a gait that does not exist at (V, D, G) is null as a whole). Each Fill starts
// from its gait's keys, all null, and sets only keys among them.
using Json = nlohmann::json;

Json Keys(std::initializer_list<const char*> keys) {
  Json j = Json::object();
  for (const char* key : keys) j[key] = nullptr;
  return j;
}

Json Fill(Json shape, std::initializer_list<std::pair<const char*, Json>> values) {
  for (const auto& [key, value] : values) {
    if (!shape.contains(key)) throw std::logic_error(std::string("collisional JSON: no key ") + key);
    shape[key] = value;
  }
  return shape;
}

Json WalkingShape() {
  return Keys({"cost", "cost_negative", "positive_work", "negative_work", "pushoff_impulse",
               "heelstrike_impulse", "heelstrike_speed", "pushoff_speed", "least_leg_force", "arc_passes_top",
               "angle", "feasible"});
}
Json ImpulsiveShape() {
  return Keys({"cost", "cost_negative", "positive_work", "negative_work", "feasible"});
}
Json PendularShape() {
  return Keys({"cost", "cost_negative", "positive_work", "negative_work", "angle", "heelstrike_angle",
               "pushoff_angle", "flight_fraction", "arc_speed", "arc_entry_speed", "arc_exit_speed",
               "pushoff_impulse", "heelstrike_impulse", "feasible", "complete"});
}
Json FlatShape() {
  return Keys({"cost", "feasible", "height"});
}
Json PassiveShape() {
  return Keys({"exists", "speed", "heelstrike_speed", "pushoff_speed"});
}

Json Report(double speed, double step, double slope, Json walking, Json impulsive, Json pendular, Json flat,
            Json passive, GaitLabel optimal, double optimal_cost) {
  return {{"speed", speed},
          {"step", step},
          {"slope", slope},
          {"walking", std::move(walking)},
          {"impulsive_running", std::move(impulsive)},
          {"pendular_running", std::move(pendular)},
          {"flat_walking", std::move(flat)},
          {"passive_walking", std::move(passive)},
          {"lower_bound", std::max(0.0, std::sin(slope))},
          {"optimal", GaitLabelName(optimal)},
          {"optimal_cost", optimal_cost}};
}

// The collisional gaits on level ground (docs/collisional.md): the works and impulses the slope's
// gaits give separately are null here, passive walking does not exist (exists false).
Json LevelCollisionalJson(double speed, double step) {
  const CollisionalGaits g = Collisional(speed, step);
  const PendularRun& p = g.pendular_running;
  return Report(speed, step, 0.0,
                Fill(WalkingShape(), {{"cost", g.walking.cost},
                                      {"feasible", g.walking.feasible},
                                      {"pushoff_speed", g.walking.pushoff_speed},
                                      {"angle", g.walking.half_angle}}),
                Fill(ImpulsiveShape(), {{"cost", g.impulsive_running}, {"feasible", true}}),
                Fill(PendularShape(), {{"cost", p.cost},
                                       {"feasible", p.feasible},
                                       {"angle", p.angle},
                                       {"flight_fraction", p.flight_fraction},
                                       {"arc_speed", p.arc_speed},
                                       {"pushoff_impulse", p.pushoff_impulse}}),
                Fill(FlatShape(), {{"cost", g.flat_walking.cost},
                                   {"feasible", g.flat_walking.feasible},
                                   {"height", g.flat_walking.height}}),
                Fill(PassiveShape(), {{"exists", false}}), g.optimal, g.optimal_cost);
}

// The collisional gaits on a slope (docs/collisional.md, S3-S18): walking, pendular and impulsive
// running with both works, passive walking, the optimum and the lower bound of S2b; flat walking
// is not derived on a slope (null).
Json SlopeCollisionalJson(double speed, double step, double slope) {
  const SlopeCollisionalGaits gaits = CollisionalOnSlope(speed, step, slope);
  Json walking = nullptr, pendular = nullptr;
  if (gaits.walking) {
    const SlopeWalk& w = *gaits.walking;
    walking = Fill(WalkingShape(), {{"cost", w.cost},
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
                                    {"feasible", w.feasible}});
  }
  if (gaits.pendular_running) {
    const SlopePendularRun& m = *gaits.pendular_running;
    pendular = Fill(PendularShape(), {{"cost", m.cost},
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
                                      {"complete", m.complete}});  // false: the cost is an upper bound (S16)
  }
  const SlopeRun& r = gaits.impulsive_running;
  const PassiveWalk& p = gaits.passive_walking;
  return Report(speed, step, slope, std::move(walking),
                Fill(ImpulsiveShape(), {{"cost", r.cost},
                                        {"cost_negative", -r.negative_work / step},
                                        {"positive_work", r.positive_work},
                                        {"negative_work", r.negative_work},
                                        {"feasible", true}}),
                std::move(pendular), nullptr,
                Fill(PassiveShape(), {{"exists", p.exists},
                                      {"speed", p.speed ? Json(*p.speed) : Json()},
                                      {"heelstrike_speed", p.heelstrike_speed},
                                      {"pushoff_speed", p.pushoff_speed}}),
                gaits.optimal, gaits.optimal_cost);
}

// c and k of --swing-cost c[,k], checked.
std::pair<double, double> SwingCostOf(const std::vector<double>& swing) {
  if (swing.empty() || swing.size() > 2)
    throw UsageError("--swing-cost: expected c or c,k, got " + std::to_string(swing.size()) + " numbers");
  const double c = swing[0], k = swing.size() == 2 ? swing[1] : GaitProblem{}.swing_exponent;
  if (!(std::isfinite(c) && c >= 0))
    throw UsageError("--swing-cost c = " + Num(c) + ": must be finite and >= 0");
  if (!(std::isfinite(k) && k > 0))
    throw UsageError("--swing-cost k = " + Num(k) + ": must be finite and positive");
  return {c, k};
}

Json ChoiceJson(const std::optional<FreeStepChoice>& choice) {
  if (!choice) return nullptr;
  return {{"step", choice->step_length},
          {"gait", GaitLabelName(choice->gait)},
          {"cost", choice->cost},
          {"cost_work", choice->cost_work},
          {"cost_swing", choice->cost_swing},
          {"at_lower_bound", choice->at_lower_bound},
          {"at_upper_bound", choice->at_upper_bound}};
}

// The step length each gait would choose at (V, G) with the swing cost (docs/swing-cost.md).
Json FreeStepJson(const CollisionalArgs& args, double c, double k) {
  if (args.step != 0) throw UsageError("--free-step: the step length is what it finds; leave out --step");
  const auto [lo, hi] = ParseStepRange("--free-step", args.free_step_range);
  FreeStepGaits g;
  try {
    g = FreeStepCollisional(args.speed, args.slope, c, k, lo, hi);
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--free-step: ") + e.what());  // no gait in the range (V below D/30 there)
  }
  Json report = {{"speed", args.speed},
                 {"slope", args.slope},
                 {"swing_cost", {{"c", c}, {"k", k}}},
                 {"step_range", {lo, hi}},
                 {"optimum", ChoiceJson(g.optimum)},
                 {"walking", ChoiceJson(g.walking)},
                 {"impulsive_running", ChoiceJson(g.impulsive_running)},
                 {"pendular_running", ChoiceJson(g.pendular_running)}};
  // Without a swing cost (or with too small a one) the work alone falls with D: no step is best.
  report["note"] = g.optimum.at_lower_bound
                       ? Json(
                             "D* is the range's lower bound: the work alone falls as the steps shorten, and "
                             "the swing cost (c = " +
                             Num(c) + ") does not stop it within the range")
                       : Json();
  return report;
}

}  // namespace

nlohmann::json CollisionalReport(const CollisionalArgs& args) {
  if (!(std::isfinite(args.speed) && args.speed > 0))
    throw UsageError("--speed = " + Num(args.speed) + ": must be finite and positive");
  const auto [c, k] = SwingCostOf(args.swing_cost);
  if (!(std::isfinite(args.slope) && std::abs(args.slope) < 0.5))
    throw UsageError("--slope = " + Num(args.slope) + ": must lie in (-0.5, 0.5) radians");
  // Beyond it the arc's top speed squared overflows the solve's range and the costs come out null.
  if (args.speed > 1e3)
    throw UsageError("--speed = " + Num(args.speed) + ": the arc-time solution needs V <= 1000");
  if (args.free_step) return FreeStepJson(args, c, k);
  if (args.step == 0) throw UsageError("--step: required (or --free-step)");
  if (!(args.step > 0 && args.step < 2))
    throw UsageError("--step = " + Num(args.step) + ": must lie in (0, 2)");
  if (args.speed < args.step / 25) throw UsageError("--speed: the arc-time solution needs V > D/25");
  Json report = args.slope != 0 ? SlopeCollisionalJson(args.speed, args.step, args.slope)
                                : LevelCollisionalJson(args.speed, args.step);
  // The same swing cost for every gait of (V, D): it moves no optimum at a fixed D.
  const double swing = SwingCostPerDistance(args.speed, args.step, c, k);
  report["swing_cost"] = {{"c", c},
                          {"k", k},
                          {"cost", swing},
                          {"optimal_cost_with_swing", report["optimal_cost"].get<double>() + swing}};
  return report;
}

int RunCollisional(const CollisionalArgs& args) {
  std::cout << CollisionalReport(args).dump(2) << "\n";
  return kExitOk;
}

}  // namespace gaitopt::cli
