// The problem and the solver's options from the flags the optimising subcommands share.
#include <stdexcept>

#include "app/commands.h"
#include "app/internal.h"

namespace gaitopt::cli {

GaitProblem ProblemFrom(const OptimizeArgs& a) {
  GaitProblem p;
  p.speed = a.speed;
  p.step_length = a.step;
  p.intervals = a.knots.empty() ? 2 : a.knots.front();
  p.force_max = a.force_max;
  p.force_min = a.force_min;
  p.min_stance = a.min_stance;
  p.smoothing = a.smoothing;
  p.smoothing_speed = a.smoothing_speed;
  p.end_refinement = a.end_refinement;
  p.slope = a.slope;
  if (a.work_weights.size() != 2) {
    throw UsageError("--work-weights: expected two numbers B1,B2, got " +
                     std::to_string(a.work_weights.size()));
  }
  p.positive_work_weight = a.work_weights[0];
  p.negative_work_weight = a.work_weights[1];
  try {
    for (int n : a.knots) {
      p.intervals = n;
      ValidateProblem(p);
    }
  } catch (const std::invalid_argument& e) {
    throw UsageError(std::string("--") + e.what());
  }
  return p;
}

SolveOptions SolveOptionsFrom(const std::vector<int>& knots, int starts, std::uint64_t seed) {
  SolveOptions o;
  o.intervals = knots;
  o.starts = starts;
  o.seed = seed;
  return o;
}

}  // namespace gaitopt::cli
