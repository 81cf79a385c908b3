// Shared by optimize/'s tests: the problem at (V, D), its default solve, a solve's label.
#ifndef GAITOPT_TESTS_OPTIMIZE_PROBLEMS_H_
#define GAITOPT_TESTS_OPTIMIZE_PROBLEMS_H_

#include "model/trajectory.h"
#include "optimize/optimize.h"

namespace gaitopt {

// The problem at (V, D) on N intervals, other settings at their defaults.
inline GaitProblem At(double speed, double step, int intervals = GaitProblem{}.intervals) {
  GaitProblem p;
  p.speed = speed;
  p.step_length = step;
  p.intervals = intervals;
  return p;
}

inline OptimizeResult Solve(double speed, double step) {
  SolveOptions o;  // N = 8, 16, 32; 4 starts per grid, seed 1
  return Optimize(At(speed, step), o);
}

inline GaitLabel LabelOf(const GaitProblem& base, const SolveRecord& r) {
  GaitProblem p = base;
  p.intervals = r.intervals;
  return ClassifyGait(p, EvaluateGait(p, r.z)).label;
}
}  // namespace gaitopt

#endif  // GAITOPT_TESTS_OPTIMIZE_PROBLEMS_H_
