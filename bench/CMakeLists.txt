add_executable(optimizer_bench optimizer_bench.cc)
target_link_libraries(optimizer_bench PRIVATE gaitopt_optimize benchmark::benchmark gaitopt_warnings)

add_executable(sim_bench sim_bench.cc)
target_link_libraries(sim_bench PRIVATE sim benchmark::benchmark gaitopt_warnings)

add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE render gaitopt_optimize benchmark::benchmark gaitopt_warnings)

if(GAITOPT_HAVE_IPOPT)
  target_link_libraries(optimizer_bench PRIVATE gaitopt_ipopt)
  target_compile_definitions(optimizer_bench PRIVATE GAITOPT_HAVE_IPOPT)
  add_executable(ipopt_bench ipopt_bench.cc)
  target_link_libraries(ipopt_bench PRIVATE gaitopt_ipopt gaitopt_optimize benchmark::benchmark gaitopt_warnings)
endif()

add_executable(sweep_bench sweep_bench.cc)
target_link_libraries(sweep_bench PRIVATE gaitopt_map benchmark::benchmark gaitopt_warnings)
