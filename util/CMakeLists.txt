# The parallel-for and the interrupt flag, header-only.
add_library(gaitopt_util INTERFACE)
target_include_directories(gaitopt_util INTERFACE ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitopt_util INTERFACE Threads::Threads)
