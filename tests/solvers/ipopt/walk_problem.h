// The canonical walk (V, D) = (0.5, 0.5) on N intervals with end refinement m: the problem the
// IPOPT tests and bench/ipopt_bench.cc solve.
#ifndef GAITOPT_TESTS_SOLVERS_IPOPT_WALK_PROBLEM_H_
#define GAITOPT_TESTS_SOLVERS_IPOPT_WALK_PROBLEM_H_

#include "model/problem.h"

namespace gaitopt::testing {

inline GaitProblem Walk(int intervals, int end_refinement) {
  GaitProblem p;
  p.speed = 0.5;
  p.step_length = 0.5;
  p.intervals = intervals;
  p.end_refinement = end_refinement;
  return p;
}

}  // namespace gaitopt::testing

#endif  // GAITOPT_TESTS_SOLVERS_IPOPT_WALK_PROBLEM_H_
