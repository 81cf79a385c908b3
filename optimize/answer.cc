// "The answer" of a multi-grid solve, its error, and what a user must read before trusting it
// (docs/optimizing.md, "The answer and its error").
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <optional>
#include <string>
#include <vector>

#include "analytic/collisional.h"
#include "model/trajectory.h"
#include "optimize/internal.h"
#include "optimize/optimize.h"

namespace gaitopt {

namespace {

constexpr const char* kQuadratic = "C_inf (quadratic)";
constexpr const char* kLinear = "C_inf (linear)";
constexpr const char* kFinest = "C (finest grid)";

// The part of the extrapolation |C_finest - C_inf| the quadratic C_inf's error may reach beyond the
// fits' disagreement, on the end-refined grid and on the paper's even grid: measured against the
// analytic optimum (docs/optimizing.md, "The answer and its error"; at most 2.8e-3 and 3.5e-2 were
// needed).
constexpr double kCorrectionFraction = 5e-3;
constexpr double kEvenGridCorrectionFraction = 5e-2;
// Two costs this close (relative) are one: the series no longer changes (cf. LastThreeAreFlat).
constexpr double kFlat = 1e-9;
// A peak force this close to F_max (relative) lies on it: IPOPT's interior point stops short of an
// active bound, by 1.4e-6 at (1.1, 1.6).
constexpr double kBoundTolerance = 1e-5;

std::string Format(const char* format, double a) {
  char text[64];
  std::snprintf(text, sizeof text, format, a);
  return text;
}

// The grids from `first` on, by N where known, else by n.
std::string GridList(const AnswerInputs& in, size_t first) {
  std::string s;
  const bool by_knots = in.knots.size() == in.sizes.size();
  for (size_t i = first; i < in.sizes.size(); ++i)
    s += (s.empty() ? "" : ", ") + (by_knots ? std::to_string(in.knots[i]) : Format("%g", in.sizes[i]));
  return s;
}

double GridName(const AnswerInputs& in, size_t i) {
  return in.knots.size() == in.sizes.size() ? in.knots[i] : in.sizes[i];
}

// The sentence of an active bound, and its effect added to `error` where estimated.
std::string BoundSentence(const AnswerInputs::ActiveBound& b, const char* what, const char* reached_name,
                          std::optional<double>& error) {
  char text[512];
  if (b.effect && b.effect->resolved) {
    const double change = std::abs(b.effect->cost_change);
    if (error) *error += change;
    std::snprintf(
        text, sizeof text,
        "the gait lies on its %s (%s %g, %s %.6g): relaxing it to %g changes C by %.2g, added to the "
        "answer's estimated error; raise or lower %s if that bound is not meant",
        what, b.flag, b.bound, reached_name, b.reached, b.effect->relaxed, b.effect->cost_change, b.flag);
  } else {
    std::snprintf(text, sizeof text,
                  "the gait lies on its %s (%s %g, %s %.6g): its effect on C is not estimated and not in the "
                  "answer's estimated error; change %s to see whether C depends on it",
                  what, b.flag, b.bound, reached_name, b.reached, b.flag);
  }
  return text;
}

}  // namespace

namespace {

// The answer of fewer than three converged grids (a.value and a.source start as the finest C's).
void AnswerFewGrids(const AnswerInputs& in, CostAnswer& a) {
  const std::vector<double>& n = in.sizes;
  const std::vector<double>& c = in.costs;
  const size_t k = c.size();
  const double finest = in.finest_cost, flat = kFlat * std::abs(finest);
  char text[512];
  if (k < 2) {
    std::snprintf(text, sizeof text, "grid too coarse to extrapolate: %s",
                  k == 1 ? "only one grid converged (N = " : "no grid converged");
    std::string s = text;
    if (k == 1) s += GridList(in, 0) + ")";
    s += ", so the answer is the finest grid's " + std::string(in.quantity) +
         " with no estimated error (it is not C_inf, typically above it by C/N); add coarser and "
         "finer grids to --knots, e.g. 8,16,32";
    a.fallbacks.push_back(s);
  } else if (k == 2) {
    const double linear = ExtrapolateCost(n, c, 1);
    const double step = c[0] - c[1];
    if (std::abs(step) <= flat) {
      a.estimated_error = std::abs(step);
    } else if (step < 0) {
      a.estimated_error = std::abs(step);
      std::snprintf(
          text, sizeof text,
          "%s(N) is not monotone: it rises from %.6f (N = %g) to %.6f (N = %g), so a grid is on another "
          "branch and no extrapolation is made; the answer is the finest grid's %s with their "
          "difference as its error; add grids to --knots",
          in.quantity, c[0], GridName(in, 0), c[1], GridName(in, 1), in.quantity);
      a.fallbacks.emplace_back(text);
    } else {
      a.value = linear;
      a.source = kLinear;
      a.estimated_error = std::abs(finest - linear);
      std::snprintf(
          text, sizeof text,
          "only two grids converged (N = %s): the order of convergence is not observed, so the answer is "
          "the linear C_inf with the whole extrapolation %.2g as its error; add a third grid to --knots",
          GridList(in, 0).c_str(), std::abs(finest - linear));
      a.fallbacks.emplace_back(text);
    }
  }
}

// The answer of three or more converged grids: flat, turned, above the finest C, of an order out
// of range, or the quadratic C_inf with its error (docs/optimizing.md, "The answer and its error").
void AnswerThreeOrMore(const AnswerInputs& in, CostAnswer& a) {
  const std::vector<double>& n = in.sizes;
  const std::vector<double>& c = in.costs;
  const size_t k = c.size();
  const double finest = in.finest_cost, flat = kFlat * std::abs(finest);
  char text[512];
  const double linear = ExtrapolateCost(n, c, 1);
  const double quadratic = ExtrapolateCost(n, c, 2);
  const double c1 = c[k - 3], c2 = c[k - 2], c3 = c[k - 1];
  const std::string grids = GridList(in, k - 3);
  if (LastThreeAreFlat(c) || (c1 - c2 > flat && std::abs(c2 - c3) <= flat)) {
    // Exact at any N (impulsive running), or from the second finest grid on (a bound reached, as
    // uphill at the slope's lower bound): nothing to extrapolate; the three's spread as the error.
    a.estimated_error = std::max({std::abs(c1 - finest), std::abs(c2 - finest), std::abs(c3 - finest)});
  } else if (!(c1 - c2 > flat && c2 - c3 > flat)) {
    // The series turns: one grid is stuck on a worse local optimum or another branch. The limit
    // lies below the cheapest of the three (finer grids contain coarser ones' forces) by about
    // one more step of a first-order series: the finest C's excess over the cheapest plus the
    // largest step.
    const double cheapest = std::min({c1, c2, c3});
    a.estimated_error = (finest - cheapest) + std::max(std::abs(c1 - c2), std::abs(c2 - c3));
    std::snprintf(
        text, sizeof text,
        "%s(N) is not monotone on N = %s (%.6f, %.6f, %.6f): a grid is on another branch or a worse "
        "local optimum, so no extrapolation is made; the answer is the finest grid's %s with its excess "
        "over the cheapest grid plus the largest step as its error; add starts (--starts) or grids "
        "(--knots) until it decreases",
        in.quantity, grids.c_str(), c1, c2, c3, in.quantity);
    a.fallbacks.emplace_back(text);
  } else {
    const std::optional<double> order = ObservedOrder(n, c);
    const std::string order_text = order ? Format("%.3g", *order) : std::string("undefined");
    if (quadratic > finest || linear > finest) {
      a.estimated_error = std::max(std::abs(quadratic - finest), std::abs(linear - finest));
      std::snprintf(
          text, sizeof text,
          "the extrapolation on N = %s (observed order %s) lies above the finest grid's %s (%.6f), "
          "which a decreasing series does not allow: the answer is the finest %s with that excess as "
          "its error; add finer grids (--knots, --max-knots)",
          grids.c_str(), order_text.c_str(), in.quantity, finest, in.quantity);
      a.fallbacks.emplace_back(text);
    } else if (!order || *order < 0.5 || *order > 2) {
      a.value = linear;
      a.source = kLinear;
      a.estimated_error = std::max(std::abs(finest - linear), std::abs(quadratic - linear));
      std::snprintf(
          text, sizeof text,
          "the observed order of convergence on N = %s is %s, outside [0.5, 2]: the grids are not "
          "asymptotic, so the answer is the linear C_inf with the whole extrapolation as its error; "
          "add finer grids (--knots, --max-knots)",
          grids.c_str(), order_text.c_str());
      a.fallbacks.emplace_back(text);
    } else {
      a.value = quadratic;
      a.source = kQuadratic;
      const double fraction = in.even_grid ? kEvenGridCorrectionFraction : kCorrectionFraction;
      double error = std::max(std::abs(quadratic - linear), fraction * std::abs(finest - quadratic));
      if (k >= 4) {
        const std::vector<double> n_prev(n.begin(), n.end() - 1), c_prev(c.begin(), c.end() - 1);
        error = std::max(error, std::abs(quadratic - ExtrapolateCost(n_prev, c_prev, 2)));
      } else if (in.late_series) {
        // Three grids of a basin found late: neither a fourth grid nor the calibration checks the
        // fit (at (1.009, 0.65), N = 64, 128, 256, it errs by 0.2 of the extrapolation).
        error = std::max(error, std::abs(finest - quadratic));
        std::snprintf(text, sizeof text,
                      "the basin was found first on N = %g, so only N = %s converged into it and no "
                      "coarser grid checks the quadratic fit: the whole extrapolation is its error; add "
                      "finer grids (--max-knots)",
                      GridName(in, 0), GridList(in, 0).c_str());
        a.fallbacks.emplace_back(text);
      }
      a.estimated_error = error;
    }
  }
}

}  // namespace

CostAnswer AnswerFromSeries(const AnswerInputs& in) {
  CostAnswer a;
  a.value = in.finest_cost;
  a.source = kFinest;
  if (in.costs.size() < 3)
    AnswerFewGrids(in, a);
  else
    AnswerThreeOrMore(in, a);
  if (in.force_bound)
    a.fallbacks.push_back(BoundSentence(*in.force_bound, "force bound", "peak force", a.estimated_error));
  if (in.stance_bound)
    a.fallbacks.push_back(BoundSentence(*in.stance_bound, "stance bound", "stance time", a.estimated_error));
  return a;
}

CostAnswer AnswerCost(double finest_cost, std::optional<double> cost_extrapolated,
                      std::optional<double> cost_extrapolated_quadratic) {
  CostAnswer a;
  a.value = finest_cost;
  a.source = kFinest;
  if (cost_extrapolated_quadratic && cost_extrapolated && *cost_extrapolated_quadratic <= finest_cost &&
      *cost_extrapolated <= finest_cost) {
    a.value = *cost_extrapolated_quadratic;
    a.source = kQuadratic;
    a.estimated_error = std::abs(*cost_extrapolated_quadratic - *cost_extrapolated);
  } else if (cost_extrapolated && *cost_extrapolated <= finest_cost) {
    a.value = *cost_extrapolated;
    a.source = kLinear;
    a.estimated_error = finest_cost - *cost_extrapolated;
  }
  return a;
}

bool ForceBoundActive(const OptimizeResult& r) {
  return r.status == SolveStatus::kConverged &&
         r.features.peak_force >= (1 - kBoundTolerance) * r.problem.force_max;
}

bool StanceBoundActive(const OptimizeResult& r) {
  // The same relative tolerance as the force bound's: IPOPT's interior point stops 1.8e-6 (relative)
  // above epsilon at (1.5, 0.5).
  return r.status == SolveStatus::kConverged &&
         std::abs(r.trajectory.stance_time - r.problem.min_stance) <= kBoundTolerance * r.problem.min_stance;
}

namespace {

// Which series an answer is of: C, C_w, or the free step's objective C_w + C_swing.
enum class Quantity { kCost, kWeighted, kObjective };

// The inputs of the answer of `quantity` of `r`.
AnswerInputs InputsOf(const OptimizeResult& r, Quantity quantity) {
  const bool weighted = quantity == Quantity::kWeighted;
  AnswerInputs in;
  in.quantity = quantity == Quantity::kCost ? "C" : weighted ? "C_w" : "C_w + C_swing";
  in.finest_cost = quantity == Quantity::kCost ? r.trajectory.cost
                   : weighted                  ? r.trajectory.cost_weighted
                              : r.trajectory.cost_weighted + r.problem.swing_cost_per_distance();
  in.even_grid = r.problem.end_refinement == 0;
  const bool finest_converged =
      r.status == SolveStatus::kConverged && !r.best_per_grid.empty() && r.best_per_grid.back() >= 0;
  if (finest_converged && r.best_per_grid.size() == r.options.intervals.size()) {
    for (size_t g = 0; g < r.best_per_grid.size(); ++g) {
      if (r.best_per_grid[g] < 0) continue;
      GaitProblem p = r.problem;
      p.intervals = r.options.intervals[g];
      const SolveRecord& best = r.solves[r.best_per_grid[g]];
      if (best.step_length > 0) p.step_length = best.step_length;  // each grid's own D (free step)
      in.sizes.push_back(p.grid_size());
      in.knots.push_back(p.intervals);
      in.costs.push_back(quantity == Quantity::kCost ? best.cost
                         : weighted ? EvaluateGait(p, best.z, best.segment_starts).cost_weighted
                                    : best.objective);
    }
    in.costs.back() = in.finest_cost;  // the reported gait's, evaluated alike
    in.late_series = r.best_per_grid.front() < 0;
  }
  if (ForceBoundActive(r))
    in.force_bound =
        AnswerInputs::ActiveBound{"--force-max", r.problem.force_max, r.features.peak_force, r.force_bound};
  if (StanceBoundActive(r))
    in.stance_bound = AnswerInputs::ActiveBound{"--min-stance", r.problem.min_stance,
                                                r.trajectory.stance_time, r.stance_bound};
  return in;
}

CostAnswer Decide(const OptimizeResult& r, Quantity quantity) {
  const bool weighted = quantity != Quantity::kCost;
  AnswerInputs in = InputsOf(r, quantity);
  if (in.costs.empty() && r.status == SolveStatus::kConverged && quantity != Quantity::kObjective) {
    // No series (a result assembled from its fits alone): the three-number answer, and the bounds.
    CostAnswer a = weighted
                       ? AnswerCost(r.trajectory.cost_weighted, r.cost_weighted_extrapolated,
                                    r.cost_weighted_extrapolated_quadratic)
                       : AnswerCost(r.trajectory.cost, r.cost_extrapolated, r.cost_extrapolated_quadratic);
    AnswerInputs bounds_only;
    bounds_only.force_bound = in.force_bound;
    bounds_only.stance_bound = in.stance_bound;
    bounds_only.sizes = {1, 2};
    bounds_only.costs = {a.value, a.value};
    bounds_only.finest_cost = a.value;
    const CostAnswer b = AnswerFromSeries(bounds_only);
    if (a.estimated_error && b.estimated_error) *a.estimated_error += *b.estimated_error;
    a.fallbacks = b.fallbacks;
    return a;
  }
  return AnswerFromSeries(in);
}

}  // namespace

void DecideAnswer(OptimizeResult& r) {
  r.answer.reset();
  r.answer_weighted.reset();
  r.answer_objective.reset();
  r.answer = Decide(r, Quantity::kCost);
  r.answer_weighted = r.problem.unweighted() ? *r.answer : Decide(r, Quantity::kWeighted);
  if (r.problem.free_step) r.answer_objective = Decide(r, Quantity::kObjective);
}

CostAnswer AnswerCost(const OptimizeResult& r) {
  return r.answer ? *r.answer : Decide(r, Quantity::kCost);
}

CostAnswer AnswerCostWeighted(const OptimizeResult& r) {
  if (r.answer_weighted) return *r.answer_weighted;
  return r.problem.unweighted() ? AnswerCost(r) : Decide(r, Quantity::kWeighted);
}

double AnswerObjective(const OptimizeResult& r) {
  if (r.answer_objective) return r.answer_objective->value;
  if (r.problem.free_step) return Decide(r, Quantity::kObjective).value;
  return AnswerCostWeighted(r).value + r.problem.swing_cost_per_distance();
}

}  // namespace gaitopt
