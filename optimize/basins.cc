// The starts of one grid and the basins they fall into (docs/optimizing.md, "Basins"): seeded
// starts converge into basins, each basin is continued onto the next grid by a warm start from its
// own solution, and a basin that can no longer be the cheapest is dropped.
#include <algorithm>
#include <cmath>
#include <utility>
#include <vector>

#include "model/trajectory.h"
#include "optimize/multigrid.h"
#include "optimize/optimize.h"
#include "util/parallel.h"

namespace gaitopt {

namespace {

// One solve to make on a grid: a seeded or extra start, or a basin's warm start.
struct GridTask {
  StartKind kind;
  StartPoint start;
  int basin = -1;  // the basin a warm start continues; -1 for a seeded start
};

// Two converged solves of one grid lie in one basin where their labels agree and their costs agree
// to this, relative: far above the solvers' tolerances (1e-10) and the spread of one optimum
// reached from different starts (~1e-9), far below the gaps between distinct optima (> 1e-4).
constexpr double kSameBasin = 1e-6;

}  // namespace

std::pair<std::vector<double>, std::vector<double>> MultiGrid::Series(const Basin& b) const {
  std::vector<double> sizes, costs;
  for (size_t g = 0; g < b.per_grid.size(); ++g) {
    if (b.per_grid[g] < 0) continue;
    sizes.push_back(OnGrid(grids[g]).grid_size());
    costs.push_back(out.solves[b.per_grid[g]].cost);
  }
  return {sizes, costs};
}

void MultiGrid::SolveGrid(size_t g) {
  const GaitProblem p = OnGrid(grids[g]);
  for (Basin& b : out.basins) b.per_grid.resize(grids.size(), -1);
  bool any_live = false;
  for (const Basin& b : out.basins) any_live |= b.live;
  std::vector<GridTask> tasks;
  if (options.starts_on_every_grid || g == 0 || !any_live) {
    for (int k = 0; k < options.starts; ++k) {
      if (k == 0)
        tasks.push_back({StartKind::kWalking, WalkingStart(p)});
      else if (k == 1)
        tasks.push_back({StartKind::kRunning, StartPoint{RunningStart(p), {}}});
      else if (k == 2)
        tasks.push_back({StartKind::kPendular, PendularStart(p)});
      else
        tasks.push_back({StartKind::kRandom, StartPoint{RandomStart(p, options.seed, k), {}}});
    }
    for (const StartPoint& extra : options.extra_starts)
      tasks.push_back({StartKind::kNeighbour, ResampleStart(extra, p)});
  }
  for (size_t b = 0; b < out.basins.size(); ++b) {
    const Basin& basin = out.basins[b];
    if (!basin.live || g == 0 || basin.per_grid[g - 1] < 0) continue;
    const SolveRecord& from = out.solves[basin.per_grid[g - 1]];
    tasks.push_back(
        {StartKind::kWarm, ResampleStart(FromSolve(OnGrid(from.intervals), from), p), static_cast<int>(b)});
  }
  // Every task in parallel, recorded in task order with its label, so that the basins and the
  // result do not depend on the thread count.
  const int count = static_cast<int>(tasks.size());
  std::vector<std::vector<SolveRecord>> records(count);
  std::vector<GaitLabel> labels(count, GaitLabel::kOther);
  std::vector<char> converged(count, 0);
  ParallelFor(count, options.jobs, [&](int k) {
    const SolveOptions& o = tasks[k].kind == StartKind::kWarm ? continuation : options;
    converged[k] = SolveAndRecord(p, tasks[k].start, tasks[k].kind, k, count + k, o, records[k]);
    if (converged[k]) {
      const SolveRecord& r = records[k].back();
      labels[k] = ClassifyGait(p, EvaluateGait(p, r.z, r.segment_starts)).label;
    }
  });
  std::vector<int> last(count, -1);
  for (int k = 0; k < count; ++k) {
    for (SolveRecord& r : records[k]) out.solves.push_back(std::move(r));
    last[k] = static_cast<int>(out.solves.size()) - 1;
  }
  std::vector<GaitLabel> basin_label(out.basins.size(), GaitLabel::kOther);
  // Warm starts first: each continues its own basin.
  for (int k = 0; k < count; ++k) {
    if (tasks[k].basin < 0 || !converged[k]) continue;
    out.basins[tasks[k].basin].per_grid[g] = last[k];
    basin_label[tasks[k].basin] = labels[k];
  }
  // Then each seeded start joins the basin it converged into, or founds one.
  for (int k = 0; k < count; ++k) {
    if (tasks[k].basin >= 0 || !converged[k]) continue;
    const double cost = out.solves[last[k]].cost;
    int joined = -1;
    for (size_t b = 0; b < out.basins.size() && joined < 0; ++b) {
      const int here = out.basins[b].per_grid[g];
      if (here >= 0 && basin_label[b] == labels[k] &&
          std::abs(out.solves[here].cost - cost) <= kSameBasin * std::abs(cost))
        joined = static_cast<int>(b);
    }
    if (joined < 0) {
      Basin fresh;
      fresh.per_grid.assign(grids.size(), -1);
      out.basins.push_back(fresh);
      basin_label.push_back(labels[k]);
      joined = static_cast<int>(out.basins.size()) - 1;
      out.basins[joined].per_grid[g] = last[k];
    } else if (cost < out.solves[out.basins[joined].per_grid[g]].cost) {
      out.basins[joined].per_grid[g] = last[k];
    }
    out.basins[joined].landed.push_back(last[k]);
  }
  // Keep the basins within basin_margin of this grid's cheapest, at most max_basins of them.
  std::vector<int> order;
  for (size_t b = 0; b < out.basins.size(); ++b) {
    out.basins[b].live = out.basins[b].per_grid[g] >= 0;
    if (out.basins[b].live) order.push_back(static_cast<int>(b));
  }
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) {
    return out.solves[out.basins[a].per_grid[g]].cost < out.solves[out.basins[b].per_grid[g]].cost;
  });
  for (size_t i = 0; i < order.size(); ++i) {
    const double cost = out.solves[out.basins[order[i]].per_grid[g]].cost;
    const double cheapest = out.solves[out.basins[order[0]].per_grid[g]].cost;
    if (static_cast<int>(i) >= options.max_basins || cost > (1 + options.basin_margin) * cheapest)
      out.basins[order[i]].live = false;
  }
}

void MultiGrid::RankBasins() {
  out.basin = -1;
  for (size_t b = 0; b < out.basins.size(); ++b) {
    Basin& basin = out.basins[b];
    basin.per_grid.resize(grids.size(), -1);
    basin.finest = -1;
    for (const int s : basin.per_grid) basin.finest = s >= 0 ? s : basin.finest;
    if (basin.finest < 0) continue;
    const SolveRecord& finest = out.solves[basin.finest];
    GaitProblem p = OnGrid(finest.intervals);
    basin.gait = ClassifyGait(p, EvaluateGait(p, finest.z, finest.segment_starts)).label;
    basin.cost = finest.cost;
    const auto [sizes, costs] = Series(basin);
    std::optional<double> linear, quadratic;
    if (costs.size() >= 2) linear = ExtrapolateCost(sizes, costs, 1);
    if (costs.size() >= 3) quadratic = ExtrapolateCost(sizes, costs, 2);
    basin.answer = AnswerCost(basin.cost, linear, quadratic).value;
    // Only a basin on the finest grid is a candidate: the result is the finest grid's gait.
    if (basin.per_grid.back() < 0) continue;
    if (out.basin < 0 || basin.answer < out.basins[out.basin].answer) out.basin = static_cast<int>(b);
  }
}

std::vector<int> MultiGrid::Contenders() const {
  double least_finest = INFINITY;
  for (const Basin& b : out.basins) {
    if (b.live && b.per_grid.back() >= 0) least_finest = std::min(least_finest, out.solves[b.per_grid.back()].cost);
  }
  std::vector<int> contenders;
  for (size_t b = 0; b < out.basins.size(); ++b) {
    const Basin& basin = out.basins[b];
    if (basin.live && basin.per_grid.back() >= 0 && basin.answer <= least_finest)
      contenders.push_back(static_cast<int>(b));
  }
  return contenders;
}

}  // namespace gaitopt
