# model/: the stance integrator and its sensitivities against the exact arcs (stance_test, which
# also drives a first SLSQP solve, solvers/, from the seeded starts of optimize/).
gaitopt_gtest(model_stance_test stance_test.cc LIBS gaitopt_model gaitopt_optimize LABEL quick)
# The muscle's work with a series tendon against the leg's, the energy balance and a quadrature.
gaitopt_gtest(model_tendon_test tendon_test.cc LIBS gaitopt_model gaitopt_optimize LABEL quick)
