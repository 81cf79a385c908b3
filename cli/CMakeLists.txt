# The gaitopt command line: parses, calls the libraries, prints. No physics here.
# The figures need Debian's matplotlib, which belongs to Debian's interpreter, not to whatever
# python3 comes first on PATH.
set(GAITOPT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib, for the figures")
add_executable(gaitopt main.cc commands.cc map_commands.cc plot_command.cc provenance.cc ranges.cc)
add_dependencies(gaitopt gaitopt_build_info)
target_include_directories(gaitopt PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(gaitopt PRIVATE GAITOPT_VERSION="${PROJECT_VERSION}" GAITOPT_SCRIPTS_DIR="${PROJECT_SOURCE_DIR}/scripts"
  GAITOPT_PYTHON="${GAITOPT_PYTHON}")
target_link_libraries(gaitopt PRIVATE optimizer sim render CLI11::CLI11 NLopt::nlopt Boost::headers Threads::Threads gaitopt_warnings)
