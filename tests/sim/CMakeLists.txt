# sim/: MuJoCo's replay of a gait against the optimizer's integrator.
gaitopt_gtest(sim_replay_test replay_test.cc LIBS sim)
set(_slow ReplayTest.OptimisedGaitsOnASlopeMeetBothAgreementsAndLiftTheMassBySinG:ReplayTest.LongReplayOfAnUnstableWalkWarnsAtTheStepWhereItDiverges:Map/SpreadReplayTest.*)
gaitopt_gtest_tests(sim_replay_test quick FILTER -${_slow})
gaitopt_gtest_tests(sim_replay_test slow FILTER ${_slow})

# The model's load-time check of the MJCF (one line naming each mismatch).
gaitopt_gtest(sim_model_test model_test.cc LIBS sim LABEL quick)
# One Model shared by replays on two threads, each equal to its replay alone.
gaitopt_gtest(sim_threads_test threads_test.cc LIBS sim LABEL slow PROCESSORS 2)
