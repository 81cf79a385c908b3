# The gait map: the resumable parallel sweep (pieces, the cells file and its ledger; on threads or
# on worker processes, one schedule for both sweeps) and the map's statistics against the analytic
# map; under MPI (optional), the sweep across ranks.
add_library(gaitopt_map map_summary.cc process_sweep.cc schedule.cc sweep.cc)
target_link_libraries(gaitopt_map PUBLIC gaitopt_optimize nlohmann_json::nlohmann_json gaitopt_util PRIVATE gaitopt_warnings)
if(GAITOPT_HAVE_MPI)
  add_library(gaitopt_mpi mpi/mpi_sweep.cc)
  target_link_libraries(gaitopt_mpi PUBLIC gaitopt_map PRIVATE MPI::MPI_CXX Threads::Threads gaitopt_warnings)
endif()
