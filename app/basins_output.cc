// What the gait file and the summary say of the basins of a multi-start (docs/optimizing.md,
// "Basins"): how unique the reported optimum looks.
#include <algorithm>
#include <cstdio>
#include <ostream>

#include "app/internal.h"

namespace gaitopt::cli {

namespace {

// The cheapest answer among the basins other than the reported one; none where there is no other.
int SecondBasin(const OptimizeResult& r) {
  int second = -1;
  for (size_t b = 0; b < r.basins.size(); ++b) {
    if (static_cast<int>(b) == r.basin || r.basins[b].finest < 0) continue;
    if (second < 0 || r.basins[b].answer < r.basins[second].answer) second = static_cast<int>(b);
  }
  return second;
}

}  // namespace

nlohmann::json BasinsJson(const OptimizeResult& r) {
  nlohmann::json basins = nlohmann::json::array();
  for (size_t b = 0; b < r.basins.size(); ++b) {
    const Basin& basin = r.basins[b];
    if (basin.finest < 0) continue;
    nlohmann::json knots = nlohmann::json::array(), starts = nlohmann::json::array();
    for (const int s : basin.per_grid) {
      if (s >= 0) knots.push_back(r.solves[s].intervals);
    }
    for (const int s : basin.landed) {
      const SolveRecord& solve = r.solves[s];
      starts.push_back({{"knots", solve.intervals},
                        {"start", StartKindName(solve.start)},
                        {"solver", solve.solver},
                        {"cost", solve.cost}});
    }
    basins.push_back({{"gait", GaitLabelName(basin.gait)},
                      {"reported", static_cast<int>(b) == r.basin},
                      {"knots", knots},
                      {"cost", basin.cost},
                      {"answer", basin.answer},
                      {"starts", starts}});
  }
  return basins;
}

namespace {

// The gap's scale: the best answer's (CostErrorScale), with a series tendon at least the leg's
// W+ / D, since a spring-mass gait's muscle cost is near 0 (docs/tendon.md).
double GapScale(const OptimizeResult& r, double best) {
  const double scale = CostErrorScale(best, r.problem.slope);
  if (r.problem.rigid_tendon()) return scale;
  return std::max(scale, r.trajectory.positive_work / r.problem.step_length);
}

}  // namespace

nlohmann::json BasinGapJson(const OptimizeResult& r) {
  const int second = SecondBasin(r);
  if (r.basin < 0 || second < 0) return nullptr;
  const double best = r.basins[r.basin].answer, next = r.basins[second].answer;
  return {{"gait", GaitLabelName(r.basins[second].gait)},
          {"absolute", next - best},
          {"relative", (next - best) / GapScale(r, best)}};
}

nlohmann::json ActiveBoundsJson(const OptimizeResult& r) {
  const auto effect = [](const std::optional<BoundEffect>& e) -> nlohmann::json {
    if (!e) return nullptr;
    return {{"bound", e->bound},
            {"relaxed", e->relaxed},
            {"cost_change", e->resolved ? nlohmann::json(e->cost_change) : nlohmann::json(nullptr)}};
  };
  return {{"force_max", effect(r.force_bound)}, {"min_stance", effect(r.stance_bound)}};
}

void PrintBasins(const OptimizeResult& r, std::ostream& os) {
  if (r.basin < 0) return;
  int found = 0;
  size_t seeded = 0;
  for (const Basin& b : r.basins) {
    found += b.finest >= 0;
    seeded += b.landed.size();
  }
  const Basin& best = r.basins[r.basin];
  char line[256];
  std::snprintf(line, sizeof line,
                "  basins            %d; the reported one (%s) holds %zu of the %zu converged starts", found,
                GaitLabelName(best.gait), best.landed.size(), seeded);
  os << line << "\n";
  const int second = SecondBasin(r);
  if (second < 0) return;
  const Basin& next = r.basins[second];
  std::snprintf(line, sizeof line, "  second basin      %s, answer %.6f (%+.1e relative; finest N = %d)",
                GaitLabelName(next.gait), next.answer, (next.answer - best.answer) / GapScale(r, best.answer),
                r.solves[next.finest].intervals);
  os << line << "\n";
}

}  // namespace gaitopt::cli
