# sim/: MuJoCo's replay of a gait against the optimizer's integrator.
gaitopt_gtest(sim_replay_test replay_test.cc LIBS sim)
