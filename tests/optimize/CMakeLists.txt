# optimize/: seeded starts, multi-start over grids, refinement, extrapolation, the answer and its
# warnings (solve_test, which also covers the SLSQP solver of solvers/ through SolveFrom; starts_test,
# answer_test, slope_test), the classification and the paper's claims. random_start_ref.py is
# starts_test's reference for the random starts (StartsFollowFromTheSeedAlone).
gaitopt_gtest(optimize_classify_test classify_test.cc LIBS gaitopt_optimize LABEL quick)
gaitopt_gtest(optimize_claims_test claims_test.cc LIBS gaitopt_optimize LABEL slow)

gaitopt_gtest(optimize_starts_test starts_test.cc LIBS gaitopt_optimize LABEL quick)
gaitopt_gtest(optimize_answer_test answer_test.cc LIBS gaitopt_optimize LABEL quick)
gaitopt_gtest(optimize_slope_test slope_test.cc LIBS gaitopt_optimize LABEL slow)

gaitopt_gtest(optimize_solve_test solve_test.cc LIBS gaitopt_optimize)
# Each well under a second on two cores.
set(_quick
    SolveTest.RefinementStopsAtTheFinestGridAllowed SolveTest.AStartFromAGaitJudgedOnItsSegmentStartsKeepsThatThroughResampling
    SolveTest.TheStopFlagAbandonsOptimizeWithInterrupted SolveTest.AnExternalSolverStoppedMidSolveEndsOptimize
    SolveTest.AnExternalSolverIsToldWhichStartsAreSolvedGaits SolveTest.AnImpossibleForceBoundIsReportedNotConverged)
set(_threaded SolveTest.TheResultDoesNotDependOnTheThreadCount)  # Optimize on 1, then 2 threads
list(JOIN _quick : _quick)
gaitopt_gtest_tests(optimize_solve_test quick FILTER ${_quick})
gaitopt_gtest_tests(optimize_solve_test slow PROCESSORS 2 FILTER ${_threaded})
gaitopt_gtest_tests(optimize_solve_test slow FILTER -${_quick}:${_threaded})
# The free step's multi-grid solve (two SLSQP solves of a few seconds).
gaitopt_gtest(optimize_free_step_test free_step_test.cc LIBS gaitopt_optimize LABEL slow)
