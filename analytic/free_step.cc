// The free step length with a leg-swing cost (docs/swing-cost.md): the analytic gaits' cost plus
// C_swing, minimised over D at a fixed speed.
#include <algorithm>
#include <cmath>
#include <limits>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "analytic/minimize.h"
#include "model/problem.h"

namespace gaitopt {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Which cost of the collisional gaits at (V, D, G) is minimised: the optimum's, or one gait's.
enum class Which { kOptimum, kWalking, kImpulsiveRunning, kPendularRunning };

// The collisional gaits at (V, D, G); none where they are not defined (the walk below V ~ D/30).
std::optional<CollisionalGaits> GaitsAt(double speed, double step, double slope) {
  try {
    return AnalyticOptimum(speed, step, slope);
  } catch (const std::invalid_argument&) {
    return std::nullopt;
  }
}

// The cost minimised of gaits `g`: the optimum's, or one gait's; +infinity where it is infeasible.
double WorkCost(const std::optional<CollisionalGaits>& g, Which which, GaitLabel* label) {
  if (!g) return kInfinity;
  switch (which) {
    case Which::kOptimum:
      if (label) *label = g->optimal;
      return g->optimal_cost;
    case Which::kWalking: return g->walking.feasible ? g->walking.cost : kInfinity;
    case Which::kImpulsiveRunning: return g->impulsive_running;
    case Which::kPendularRunning: return g->pendular_running.feasible ? g->pendular_running.cost : kInfinity;
  }
  return kInfinity;
}

// The analytic gaits on the grid of D of every search (spacing at most 0.01), evaluated once for the
// four costs minimised over it.
struct StepGrid {
  double lo = 0, hi = 0;
  int samples = 0;
  std::vector<std::optional<CollisionalGaits>> gaits;  // at lo + (hi - lo) i / samples, i = 0..samples
};

std::optional<FreeStepChoice> Choose(double speed, double slope, double c, double k, const StepGrid& grid,
                                     Which which) {
  const auto total = [&](double d) {
    return WorkCost(GaitsAt(speed, d, slope), which, nullptr) + SwingCostPerDistance(speed, d, c, k);
  };
  const auto at = [&](int i) { return grid.lo + (grid.hi - grid.lo) * i / grid.samples; };
  int best = 0;
  double best_value = kInfinity;
  for (int i = 0; i <= grid.samples; ++i) {
    const double value = WorkCost(grid.gaits[i], which, nullptr) + SwingCostPerDistance(speed, at(i), c, k);
    if (i == 0 || value < best_value) best = i, best_value = value;
  }
  const auto [step, cost] = RefineGridMinimum(total, grid.lo, grid.hi, grid.samples, best, best_value,
                                              std::numeric_limits<double>::digits / 2);
  if (!std::isfinite(cost)) return std::nullopt;
  FreeStepChoice choice;
  choice.step_length = step;
  choice.cost_swing = SwingCostPerDistance(speed, step, c, k);
  choice.cost_work = WorkCost(GaitsAt(speed, step, slope), which, &choice.gait);
  choice.cost = choice.cost_work + choice.cost_swing;
  if (which == Which::kWalking) choice.gait = GaitLabel::kWalking;
  if (which == Which::kImpulsiveRunning) choice.gait = GaitLabel::kImpulsiveRunning;
  if (which == Which::kPendularRunning) choice.gait = GaitLabel::kPendularRunning;
  choice.at_lower_bound = step - grid.lo <= 1e-6;
  choice.at_upper_bound = grid.hi - step <= 1e-6;
  return choice;
}

}  // namespace

FreeStepGaits FreeStepCollisional(double speed, double slope, double swing_cost, double swing_exponent,
                                  double step_lo, double step_hi) {
  if (!(std::isfinite(speed) && speed > 0))
    throw std::invalid_argument("free step: speed = " + std::to_string(speed) + " must be positive");
  if (!(step_lo > 0 && step_lo < step_hi && step_hi < 2))
    throw std::invalid_argument("free step: the step range " + std::to_string(step_lo) + ":" +
                                std::to_string(step_hi) + " must be increasing within (0, 2)");
  if (!(std::isfinite(swing_cost) && swing_cost >= 0))
    throw std::invalid_argument("free step: swing cost c = " + std::to_string(swing_cost) + " must be >= 0");
  if (!(std::isfinite(swing_exponent) && swing_exponent > 0))
    throw std::invalid_argument("free step: swing exponent k = " + std::to_string(swing_exponent) +
                                " must be positive");
  StepGrid grid{step_lo, step_hi, std::max(1, static_cast<int>(std::ceil((step_hi - step_lo) / 0.01))), {}};
  for (int i = 0; i <= grid.samples; ++i)
    grid.gaits.push_back(GaitsAt(speed, step_lo + (step_hi - step_lo) * i / grid.samples, slope));
  const auto choose = [&](Which which) {
    return Choose(speed, slope, swing_cost, swing_exponent, grid, which);
  };
  FreeStepGaits g;
  const std::optional<FreeStepChoice> optimum = choose(Which::kOptimum);
  if (!optimum)
    throw std::invalid_argument("no collisional gait at V = " + std::to_string(speed) + " for any step in " +
                                std::to_string(step_lo) + ":" + std::to_string(step_hi));
  g.optimum = *optimum;
  g.walking = choose(Which::kWalking);
  g.impulsive_running = choose(Which::kImpulsiveRunning);
  g.pendular_running = choose(Which::kPendularRunning);
  return g;
}

}  // namespace gaitopt
