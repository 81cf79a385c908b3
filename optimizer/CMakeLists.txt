# The paper's transcription, its solution with NLopt SLSQP, the collisional analytics and the gait file.
add_library(optimizer
  classify.cc
  collisional.cc
  collisional_slope.cc
  gait_file.cc
  map_summary.cc
  solve.cc
  stance.cc
  sweep.cc
  transcription.cc)
target_include_directories(optimizer PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(optimizer
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt Boost::headers Threads::Threads gaitopt_warnings)
