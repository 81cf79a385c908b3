# The command layer: one function per subcommand, from checked arguments to files and printed
# results, shared by the gaitopt executable (cli/) and the Python package (python/). No physics here.
# Position-independent so that it links into the extension module.
add_library(gaitopt_app STATIC
  # One file per subcommand.
  optimize_command.cc simulate_command.cc render_command.cc collisional_command.cc boundaries_command.cc
  map_command.cc run_command.cc slopes_command.cc plot_command.cc
  # What several share: argument checks, the problem from the flags, what is written and printed.
  checks.cc problem_args.cc gait_output.cc replay_output.cc video.cc map_analytic.cc map_output.cc
  run_report.cc basins_output.cc free_step_output.cc choose_command.cc choose_summary.cc
  progress.cc provenance.cc ranges.cc resources.cc solver.cc subprocess.cc)
set_target_properties(gaitopt_app PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(gaitopt_app gaitopt_build_info)
target_include_directories(gaitopt_app PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(gaitopt_app PRIVATE GAITOPT_VERSION="${PROJECT_VERSION}"
  GAITOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GAITOPT_PYTHON="${GAITOPT_PYTHON}")
target_link_libraries(gaitopt_app PUBLIC gaitopt_io gaitopt_map sim render nlohmann_json::nlohmann_json
  PRIVATE Boost::headers Threads::Threads gaitopt_warnings)
if(GAITOPT_HAVE_MPI)
  target_link_libraries(gaitopt_app PRIVATE gaitopt_mpi)
  target_compile_definitions(gaitopt_app PRIVATE GAITOPT_HAVE_MPI)
endif()
if(GAITOPT_HAVE_IPOPT)
  target_link_libraries(gaitopt_app PRIVATE gaitopt_ipopt)
  target_compile_definitions(gaitopt_app PRIVATE GAITOPT_HAVE_IPOPT)
endif()
