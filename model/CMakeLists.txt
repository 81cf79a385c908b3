# The model: the problem, the stance dynamics and its integrator, the exact gait, the gait labels.
add_library(gaitopt_model gait_label.cc problem.cc stance.cc trajectory.cc)
target_include_directories(gaitopt_model PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitopt_model PUBLIC Eigen3::Eigen PRIVATE Boost::headers gaitopt_warnings)
