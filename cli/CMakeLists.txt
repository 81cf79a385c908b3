# The gaitopt command line: parses, calls the libraries, prints. No physics here.
# The figures need Debian's matplotlib, which belongs to Debian's interpreter, not to whatever
# python3 comes first on PATH.
set(GAITOPT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib, for the figures")
add_executable(gaitopt main.cc commands.cc map_commands.cc parallel.cc plot_command.cc progress.cc provenance.cc ranges.cc resources.cc slopes_command.cc solver.cc subprocess.cc)
add_dependencies(gaitopt gaitopt_build_info)
target_include_directories(gaitopt PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(gaitopt PRIVATE GAITOPT_VERSION="${PROJECT_VERSION}" GAITOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  GAITOPT_PYTHON="${GAITOPT_PYTHON}")
target_link_libraries(gaitopt PRIVATE optimizer sim render CLI11::CLI11 NLopt::nlopt Boost::headers Threads::Threads gaitopt_warnings)
if(GAITOPT_HAVE_MPI)
  target_link_libraries(gaitopt PRIVATE gaitopt_mpi)
  target_compile_definitions(gaitopt PRIVATE GAITOPT_HAVE_MPI)
endif()
if(GAITOPT_HAVE_IPOPT)
  target_link_libraries(gaitopt PRIVATE gaitopt_ipopt)
  target_compile_definitions(gaitopt PRIVATE GAITOPT_HAVE_IPOPT)
endif()

# `cmake --install build --prefix P` puts gaitopt on P/bin and what it reads at run time under
# P/share/gaitopt, where DataPath (resources.h) finds it.
include(GNUInstallDirs)
install(TARGETS gaitopt RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(FILES ${PROJECT_SOURCE_DIR}/models/point_mass_leg.xml DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitopt/models)
install(DIRECTORY ${PROJECT_SOURCE_DIR}/scripts/ DESTINATION ${CMAKE_INSTALL_DATADIR}/gaitopt/scripts
        FILES_MATCHING PATTERN "*.py")
