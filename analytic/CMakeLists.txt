# The collisional gaits in closed form, level and on a slope, and the analytic map boundaries.
add_library(gaitopt_analytic collisional.cc collisional_slope.cc pendular_run_slope.cc)
target_link_libraries(gaitopt_analytic PUBLIC gaitopt_model PRIVATE Boost::headers gaitopt_warnings)
