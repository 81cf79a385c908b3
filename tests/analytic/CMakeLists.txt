# analytic/: the collisional gaits of docs/collisional.md, on level ground and on a slope, against
# independent quadrature and the Python references here (collisional_ref.py, collisional_slope_ref.py,
# which tests/cli/check_values.py and collisional_slope_check.py import).
gaitopt_gtest(analytic_collisional_test collisional_test.cc LIBS gaitopt_analytic Boost::headers LABEL quick)
gaitopt_gtest(analytic_free_step_test free_step_test.cc LIBS gaitopt_analytic LABEL quick)
gaitopt_gtest(analytic_spring_mass_test spring_mass_test.cc LIBS gaitopt_analytic LABEL quick)
