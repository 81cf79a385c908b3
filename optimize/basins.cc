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

std::pair<std::vector<double>, std::vector<double>> MultiGrid::Series(const Basin& b, bool cost) const {
  std::vector<double> sizes, costs;
  for (size_t g = 0; g < b.per_grid.size(); ++g) {
    if (b.per_grid[g] < 0) continue;
    sizes.push_back(OnGrid(grids[g]).grid_size());
    const SolveRecord& s = out.solves[b.per_grid[g]];
    costs.push_back(cost ? s.cost : Ranked(base, s));
  }
  return {sizes, costs};
}

namespace {

// The tasks of grid g: the seeded starts where the grid gets them (the coarsest, every grid of
// `intervals` with starts_on_every_grid, or any grid no basin reached), and each live basin's warm
// start from its own solution on the grid before.
// Seeded start k of grid p: walking-, running-, pendular-like, then random. With the free step each
// is built at its own gait's analytic best D (the random ones at the optimum's), so that each
// family starts near its own optimum.
GridTask SeededTask(int k, const GaitProblem& grid, const MultiGrid& m) {
  GaitProblem p = grid;
  if (m.step_guesses) {
    const FreeStepGaits& g = *m.step_guesses;
    const std::optional<FreeStepChoice>& own = k == 0   ? g.walking
                                               : k == 1 ? g.impulsive_running
                                               : k == 2 ? g.pendular_running
                                                        : std::nullopt;
    p.step_length = own ? own->step_length : g.optimum.step_length;
  }
  GridTask task;
  if (k == 0)
    task = {StartKind::kWalking, WalkingStart(p)};
  else if (k == 1)
    task = {StartKind::kRunning, StartPoint{RunningStart(p), {}}};
  else if (k == 2)
    task = {StartKind::kPendular, PendularStart(p)};
  else
    task = {StartKind::kRandom, StartPoint{RandomStart(p, m.options.seed, k), {}}};
  if (p.free_step) task.start.step_length = p.step_length;
  return task;
}

std::vector<GridTask> TasksOn(const MultiGrid& m, size_t g, const GaitProblem& p) {
  const SolveOptions& o = m.options;
  const std::vector<Basin>& basins = m.out.basins;
  const bool any_live = std::any_of(basins.begin(), basins.end(), [](const Basin& b) { return b.live; });
  std::vector<GridTask> tasks;
  if (o.starts_on_every_grid || g == 0 || !any_live) {
    for (int k = 0; k < o.starts; ++k) tasks.push_back(SeededTask(k, p, m));
    for (const StartPoint& extra : o.extra_starts)
      tasks.push_back({StartKind::kNeighbour, ResampleStart(extra, p)});
    if (m.out.spring_mass)
      tasks.push_back({StartKind::kSpringMass, StartPoint{SpringMassDecision(p, *m.out.spring_mass), {}}});
  } else if (g == m.retry_grid) {
    for (const int k : m.failed_starts) tasks.push_back(SeededTask(k, p, m));
  }
  for (size_t b = 0; b < basins.size(); ++b) {
    if (!basins[b].live || g == 0 || basins[b].per_grid[g - 1] < 0) continue;
    const SolveRecord& from = m.out.solves[basins[b].per_grid[g - 1]];
    tasks.push_back(
        {StartKind::kWarm, ResampleStart(FromSolve(m.OnGrid(from.intervals), from), p), static_cast<int>(b)});
  }
  return tasks;
}

// Each task's last record (an index into out.solves) and, where it converged, its label.
struct TaskOutcome {
  int last = -1;
  bool converged = false;
  GaitLabel label = GaitLabel::kOther;
};

// Whether solves i and j of one grid, of labels a and b, lie in one basin.
bool SameBasin(const OptimizeResult& out, int i, GaitLabel a, int j, GaitLabel b) {
  const double ci = Ranked(out.problem, out.solves[i]), cj = Ranked(out.problem, out.solves[j]);
  return a == b && std::abs(ci - cj) <= kSameBasin * std::abs(ci);
}

// Basins whose warm starts reached one optimum of grid g are one basin from there on (two coarse
// optima that differ only by how far a solver went, such as an SLSQP fallback's, meet on the next
// grid): the later joins the earlier, which keeps on each grid the cheaper of the two optima and
// every start that landed in either.
void MergeCoincident(OptimizeResult& out, size_t g, std::vector<GaitLabel>& basin_label) {
  for (size_t b = 1; b < out.basins.size(); ++b) {
    const int here = out.basins[b].per_grid[g];
    if (here < 0) continue;
    for (size_t a = 0; a < b; ++a) {
      Basin& into = out.basins[a];
      if (into.per_grid[g] < 0 || !SameBasin(out, into.per_grid[g], basin_label[a], here, basin_label[b]))
        continue;
      const Basin& from = out.basins[b];
      for (size_t k = 0; k < into.per_grid.size(); ++k) {
        const int x = into.per_grid[k], y = from.per_grid[k];
        if (x < 0 || (y >= 0 && Ranked(out.problem, out.solves[y]) < Ranked(out.problem, out.solves[x])))
          into.per_grid[k] = y;
      }
      into.landed.insert(into.landed.end(), from.landed.begin(), from.landed.end());
      std::sort(into.landed.begin(), into.landed.end());
      out.basins.erase(out.basins.begin() + b);
      basin_label.erase(basin_label.begin() + b);
      --b;
      break;
    }
  }
}

// Sorts grid g's converged solves into basins: each warm start continues its own basin, and basins
// that met are merged; then each seeded start joins the basin of its label and cost (kSameBasin),
// keeping the cheaper, or founds one.
void SortIntoBasins(OptimizeResult& out, size_t grids, size_t g, const std::vector<GridTask>& tasks,
                    const std::vector<TaskOutcome>& outcomes) {
  std::vector<GaitLabel> basin_label(out.basins.size(), GaitLabel::kOther);
  for (size_t k = 0; k < tasks.size(); ++k) {
    if (tasks[k].basin < 0 || !outcomes[k].converged) continue;
    out.basins[tasks[k].basin].per_grid[g] = outcomes[k].last;
    basin_label[tasks[k].basin] = outcomes[k].label;
  }
  MergeCoincident(out, g, basin_label);
  for (size_t k = 0; k < tasks.size(); ++k) {
    if (tasks[k].basin >= 0 || !outcomes[k].converged) continue;
    const double cost = Ranked(out.problem, out.solves[outcomes[k].last]);
    int joined = -1;
    for (size_t b = 0; b < out.basins.size() && joined < 0; ++b) {
      const int here = out.basins[b].per_grid[g];
      if (here >= 0 && SameBasin(out, here, basin_label[b], outcomes[k].last, outcomes[k].label))
        joined = static_cast<int>(b);
    }
    if (joined < 0) {
      Basin fresh;
      fresh.per_grid.assign(grids, -1);
      fresh.per_grid[g] = outcomes[k].last;
      out.basins.push_back(fresh);
      basin_label.push_back(outcomes[k].label);
      joined = static_cast<int>(out.basins.size()) - 1;
    } else if (cost < Ranked(out.problem, out.solves[out.basins[joined].per_grid[g]])) {
      out.basins[joined].per_grid[g] = outcomes[k].last;
    }
    out.basins[joined].landed.push_back(outcomes[k].last);
  }
}

// Keeps live the basins converged on grid g within basin_margin of its cheapest C, at most
// max_basins of them.
void KeepCheapest(OptimizeResult& out, size_t g, const SolveOptions& o) {
  std::vector<int> order;
  for (size_t b = 0; b < out.basins.size(); ++b) {
    out.basins[b].live = out.basins[b].per_grid[g] >= 0;
    if (out.basins[b].live) order.push_back(static_cast<int>(b));
  }
  const auto cost = [&](int b) { return Ranked(out.problem, out.solves[out.basins[b].per_grid[g]]); };
  std::stable_sort(order.begin(), order.end(), [&](int a, int b) { return cost(a) < cost(b); });
  for (size_t i = 0; i < order.size(); ++i) {
    if (static_cast<int>(i) >= o.max_basins || cost(order[i]) > (1 + o.basin_margin) * cost(order[0]))
      out.basins[order[i]].live = false;
  }
}

}  // namespace

void MultiGrid::SolveGrid(size_t g) {
  const GaitProblem p = OnGrid(grids[g]);
  for (Basin& b : out.basins) b.per_grid.resize(grids.size(), -1);
  const std::vector<GridTask> tasks = TasksOn(*this, g, p);
  // Every task in parallel, recorded in task order with its label, so that the basins and the
  // result do not depend on the thread count.
  const int count = static_cast<int>(tasks.size());
  std::vector<std::vector<SolveRecord>> records(count);
  std::vector<TaskOutcome> outcomes(count);
  // A retried start is the external solver's alone: SLSQP's fallback from it lands where the
  // coarse grids' did, at the cost of a dense solve on this finer grid.
  SolveOptions retry = options;
  retry.slsqp_fallback_max_intervals = 0;
  ParallelFor(count, options.jobs, [&](int k) {
    const SolveOptions& o =
        tasks[k].kind == StartKind::kWarm ? continuation : (g == retry_grid ? retry : options);
    outcomes[k].converged = SolveAndRecord(p, tasks[k].start, tasks[k].kind, k, count + k, o, records[k]);
    if (outcomes[k].converged) {
      const SolveRecord& r = records[k].back();
      const GaitProblem at = AtSolve(p, r);
      outcomes[k].label = ClassifyGait(at, EvaluateGait(at, r.z, r.segment_starts)).label;
    }
  });
  for (int k = 0; k < count; ++k) {
    // The pendular start where the external solver stalled on it on the coarsest grid (RetryFailedStarts).
    const bool seeded = k < options.starts && tasks[k].basin < 0 && tasks[k].kind != StartKind::kNeighbour;
    if (g == 0 && seeded && tasks[k].kind == StartKind::kPendular && options.solver && !records[k].empty() &&
        records[k].front().status != SolveStatus::kConverged)
      failed_starts.push_back(k);
    for (SolveRecord& r : records[k]) out.solves.push_back(std::move(r));
    outcomes[k].last = static_cast<int>(out.solves.size()) - 1;
  }
  SortIntoBasins(out, grids.size(), g, tasks, outcomes);
  KeepCheapest(out, g, options);
}

void MultiGrid::RetryFailedStarts() {
  // Only where refinement will run (three grids or more, Refine) and may reach the grid.
  if (failed_starts.empty() || options.refine_tol <= 0 || grids.size() < 3 ||
      2 * grids.back() > options.max_intervals)
    return;
  std::vector<char> live;
  for (const Basin& b : out.basins) live.push_back(b.live);
  grids.push_back(2 * grids.back());
  retry_grid = grids.size() - 1;
  SolveGrid(retry_grid);
  // A grid on which nothing converged is not kept (as in Refine); the basins stay as they were.
  if (std::any_of(out.basins.begin(), out.basins.end(),
                  [&](const Basin& b) { return b.per_grid.back() >= 0; }))
    return;
  grids.pop_back();
  for (Basin& b : out.basins) b.per_grid.pop_back();
  for (size_t b = 0; b < live.size(); ++b) out.basins[b].live = live[b];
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
    const GaitProblem p = AtSolve(base, finest);
    basin.gait = ClassifyGait(p, EvaluateGait(p, finest.z, finest.segment_starts)).label;
    basin.cost = Ranked(base, finest);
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
    if (b.live && b.per_grid.back() >= 0)
      least_finest = std::min(least_finest, Ranked(base, out.solves[b.per_grid.back()]));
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
