# solvers/ipopt/: IPOPT on the sparse multiple-shooting transcription, only where IPOPT
# was found. The transcription's own derivative tests are in tests/transcription/.
gaitopt_gtest(ipopt_newton_decrease_test newton_decrease_test.cc LIBS gaitopt_ipopt LABEL quick)
gaitopt_gtest(ipopt_smooth_map_test smooth_map_test.cc LIBS gaitopt_ipopt gaitopt_optimize LABEL quick)
# IpoptAgreementTest's 12 tests share SLSQP's solves of the walk on three grids (Slsqp()), and
# slow_walk_test's 4 share the warm chain to N = 256 (SlowWalkChain()): each program runs as one
# ctest test, so that these are computed once, not once per test.
gaitopt_gtest(ipopt_solver_test ipopt_solver_test.cc LIBS gaitopt_ipopt gaitopt_optimize LABEL slow ONE_TEST)
gaitopt_gtest(ipopt_slow_walk_test slow_walk_test.cc LIBS gaitopt_ipopt gaitopt_optimize LABEL slow ONE_TEST)

gaitopt_gtest(ipopt_optimize_test optimize_ipopt_test.cc LIBS gaitopt_ipopt gaitopt_io)
# SolverAgreementTest's Optimize runs on every core (jobs 0); SameResultOnOneAndTwoThreads on two.
set(_threaded Map/SolverAgreementTest.*:IpoptOptimizeTest.SameResultOnOneAndTwoThreads)
gaitopt_gtest_tests(ipopt_optimize_test slow PROCESSORS 2 FILTER ${_threaded})
gaitopt_gtest_tests(ipopt_optimize_test quick FILTER OptimizeIpoptTest.TheStopFlagEndsIpoptsSolve:IpoptOptimizeTest.GaitFileRecordsTheSolver)
gaitopt_gtest_tests(ipopt_optimize_test slow
                    FILTER -${_threaded}:OptimizeIpoptTest.TheStopFlagEndsIpoptsSolve:IpoptOptimizeTest.GaitFileRecordsTheSolver)
# The answer's estimated error against the analytic optimum at a spread of points (IPOPT's warm
# chains to N = 128, about 2 s a point on two cores).
gaitopt_gtest(ipopt_answer_error_test answer_error_test.cc LIBS gaitopt_ipopt gaitopt_optimize LABEL slow PROCESSORS 2 ONE_TEST)
