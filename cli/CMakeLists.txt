# The gaitopt command line: parses, calls the libraries, prints. No physics here.
# The subcommands as a library, for the executable and for the Python bindings (python/), which
# call the same code; position-independent so that it links into the extension module.
add_library(gaitopt_commands STATIC commands.cc map_commands.cc parallel.cc plot_command.cc progress.cc
            provenance.cc ranges.cc resources.cc slopes_command.cc solver.cc subprocess.cc)
set_target_properties(gaitopt_commands PROPERTIES POSITION_INDEPENDENT_CODE ON)
add_dependencies(gaitopt_commands gaitopt_build_info)
target_include_directories(gaitopt_commands PUBLIC ${PROJECT_SOURCE_DIR} PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(gaitopt_commands PRIVATE GAITOPT_VERSION="${PROJECT_VERSION}"
  GAITOPT_SOURCE_DIR="${PROJECT_SOURCE_DIR}" GAITOPT_PYTHON="${GAITOPT_PYTHON}")
target_link_libraries(gaitopt_commands PUBLIC optimizer sim render nlohmann_json::nlohmann_json
  PRIVATE NLopt::nlopt Boost::headers Threads::Threads gaitopt_warnings)
if(GAITOPT_HAVE_MPI)
  target_link_libraries(gaitopt_commands PRIVATE gaitopt_mpi)
  target_compile_definitions(gaitopt_commands PRIVATE GAITOPT_HAVE_MPI)
endif()
if(GAITOPT_HAVE_IPOPT)
  target_link_libraries(gaitopt_commands PRIVATE gaitopt_ipopt)
  target_compile_definitions(gaitopt_commands PRIVATE GAITOPT_HAVE_IPOPT)
endif()

add_executable(gaitopt main.cc)
add_dependencies(gaitopt gaitopt_build_info)
target_include_directories(gaitopt PRIVATE ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(gaitopt PRIVATE GAITOPT_VERSION="${PROJECT_VERSION}")
target_link_libraries(gaitopt PRIVATE gaitopt_commands CLI11::CLI11 gaitopt_warnings)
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
