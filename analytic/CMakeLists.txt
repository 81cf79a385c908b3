# The collisional gaits in closed form, level and on a slope, the analytic map boundaries, and the
# step length a leg-swing cost makes best.
add_library(gaitopt_analytic collisional.cc collisional_slope.cc free_step.cc pendular_run_slope.cc spring_mass.cc)
target_link_libraries(gaitopt_analytic PUBLIC gaitopt_model PRIVATE Boost::headers gaitopt_warnings)
