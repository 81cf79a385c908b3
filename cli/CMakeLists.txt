# The gaitopt command line: parses, calls the libraries, prints. No physics here.
add_executable(gaitopt main.cc commands.cc provenance.cc)
add_dependencies(gaitopt gaitopt_build_info)
target_include_directories(gaitopt PRIVATE ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR}/generated)
target_compile_definitions(gaitopt PRIVATE GAITOPT_VERSION="${PROJECT_VERSION}")
target_link_libraries(gaitopt PRIVATE optimizer sim CLI11::CLI11 NLopt::nlopt Boost::headers Threads::Threads gaitopt_warnings)
