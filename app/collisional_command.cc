// gaitopt collisional: the analytic costs of every collisional gait at (V, D, G), as JSON.
#include <algorithm>
#include <cmath>
#include <iostream>

#include "app/commands.h"
#include "app/internal.h"

namespace gaitopt::cli {
namespace {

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

}  // namespace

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

}  // namespace gaitopt::cli
