# sim/: MuJoCo's replay of a gait against the optimizer's integrator.
gaitopt_gtest(sim_replay_test replay_test.cc LIBS sim)
set(_slow ReplayTest.OptimisedGaitsOnASlopeMeetBothAgreementsAndLiftTheMassBySinG:ReplayTest.LongReplayOfAnUnstableWalkWarnsAtTheStepWhereItDiverges:Map/SpreadReplayTest.*)
gaitopt_gtest_tests(sim_replay_test quick FILTER -${_slow})
gaitopt_gtest_tests(sim_replay_test slow FILTER ${_slow})
