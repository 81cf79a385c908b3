# The gaitopt executable: CLI11 over the command layer (app/), each group of subcommands' flags in a
# flags_*.cc of its own. No physics here.
add_executable(gaitopt main.cc flags_analytic.cc flags_gait.cc flags_sweeps.cc)
add_dependencies(gaitopt gaitopt_build_info)
target_include_directories(gaitopt PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(gaitopt PRIVATE GAITOPT_VERSION="${PROJECT_VERSION}")
target_link_libraries(gaitopt PRIVATE gaitopt_app CLI11::CLI11 gaitopt_warnings)
if(GAITOPT_HAVE_MPI)
  target_link_libraries(gaitopt PRIVATE gaitopt_mpi)
  target_compile_definitions(gaitopt PRIVATE GAITOPT_HAVE_MPI)
endif()

# `cmake --install build --prefix P` puts gaitopt on P/bin and what it reads at run time under
# P/share/gaitopt, where DataPath (resources.h) finds it.
include(GNUInstallDirs)
install(TARGETS gaitopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/models/point_mass_leg.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitopt/models)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitopt/scripts
        FILES_MATCHING PATTERN "*.py")
