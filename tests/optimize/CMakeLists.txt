# optimize/: seeded starts, multi-start over grids, refinement, extrapolation, the answer and its
# warnings (solve_test, which also covers the SLSQP solver of solvers/ through SolveFrom), the
# classification and the paper's claims. random_start_ref.py is solve_test's reference for the
# random starts (StartsFollowFromTheSeedAlone).
foreach(name classify_test claims_test solve_test)
  gaitopt_gtest(optimize_${name} ${name}.cc LIBS gaitopt_optimize)
endforeach()
