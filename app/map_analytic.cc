// The analytic side of the map and of `boundaries`: each cell's collisional gaits, the
// boundaries, and the work shared over threads or MPI ranks.
#include <cmath>
#include <limits>

#include "app/internal.h"
#include "util/parallel.h"
#ifdef GAITOPT_HAVE_MPI
#include "map/mpi/mpi_sweep.h"
#endif

namespace gaitopt::cli {

// Boundaries on every step length, in parallel, in order.
std::vector<GaitBoundaries> Boundaries(const std::vector<double>& steps, int jobs, double slope) {
  std::vector<GaitBoundaries> out(steps.size());
  // jobs >= 1 (Jobs): util/parallel.h reads 0 as all cores.
  ParallelFor(static_cast<int>(steps.size()), jobs,
              [&](int i) { out[i] = AnalyticBoundaries(steps[i], slope); });
  return out;
}

const char* const kBoundariesHeader = "step,walk_to_pendular,pendular_to_impulsive,walk_feasibility\n";
std::string BoundariesRow(double step, const GaitBoundaries& b) {
  return Num(step) + "," + Num(b.walk_to_pendular) + "," + Num(b.pendular_to_impulsive) + "," +
         Num(b.walk_feasibility) + "\n";
}

// The analytic columns of one map cell (all that map.csv and SummarizeMap read) as JSON and back,
// so that any rank can compute them; NaN (a gait a slope does not have) travels as null.
nlohmann::json MapAnalyticJson(const CollisionalGaits& g) {
  const auto number = [](double x) { return std::isnan(x) ? nlohmann::json(nullptr) : nlohmann::json(x); };
  return {number(g.walking.cost),           g.walking.feasible,
          number(g.impulsive_running),      number(g.pendular_running.cost),
          number(g.pendular_running.angle), number(g.flat_walking.cost),
          GaitLabelName(g.optimal),         number(g.optimal_cost),
          g.optimum_at_lower_bound,         g.optimum_is_upper_bound};
}
CollisionalGaits MapAnalyticFromJson(const nlohmann::json& j) {
  const auto number = [&](int k) {
    return j[k].is_null() ? std::numeric_limits<double>::quiet_NaN() : j[k].get<double>();
  };
  CollisionalGaits g;
  g.walking.cost = number(0);
  g.walking.feasible = j[1].get<bool>();
  g.impulsive_running = number(2);
  g.pendular_running.cost = number(3);
  g.pendular_running.angle = number(4);
  g.flat_walking.cost = number(5);
  g.optimal = ParseGaitLabel(j[6].get<std::string>()).value_or(GaitLabel::kOther);
  g.optimal_cost = number(7);
  g.optimum_at_lower_bound = j[8].get<bool>();
  g.optimum_is_upper_bound = j[9].get<bool>();
  return g;
}

// Independent items of the map's analytic side, as texts in order: spread over every rank under
// MPI (the solving ranks would idle otherwise), else on `jobs` threads. Results are the same
// either way. Where `stop` is set (MapArgs::stop; threads only), Interrupted before the next item:
// the boundaries alone take seconds.
std::vector<std::string> ShareWork(size_t count, int jobs, const std::atomic<bool>* stop,
                                   const std::function<std::string(size_t)>& task) {
#ifdef GAITOPT_HAVE_MPI
  if (mpi::Size() > 1)
    return mpi::ShareOnRanks(static_cast<int>(count), jobs, [&](int k) { return task(k); });
#endif
  std::vector<std::string> out(count);
  ParallelFor(static_cast<int>(count), jobs, [&](int i) {
    if (StopRequested(stop)) throw Interrupted();
    out[i] = task(i);
  });
  return out;
}

}  // namespace gaitopt::cli
