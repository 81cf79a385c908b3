# The sparse multiple-shooting transcription (knows no IPOPT) and its IPOPT TNLP adapter (knows no
# physics), issue 12.
add_library(gaitopt_ipopt
  ipopt_external_solver.cc
  interval_hessian.cc
  ipopt_solver.cc
  multiple_shooting.cc
  newton_decrease.cc)
target_include_directories(gaitopt_ipopt PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitopt_ipopt
  PUBLIC optimizer Eigen3::Eigen
  PRIVATE PkgConfig::IPOPT gaitopt_warnings)
