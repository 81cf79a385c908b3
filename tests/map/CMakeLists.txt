# map/: the sweep (pieces, resume, threads, worker processes) and the map's summary; map/mpi/ under mpirun.
gaitopt_gtest(map_summary_test map_summary_test.cc LIBS gaitopt_map LABEL quick)
gaitopt_gtest(map_sweep_test sweep_test.cc LIBS gaitopt_map)
set(_threaded SweepTest.CellsDependOnThePieceLengthOnlyNotOnThreads)  # on 3 threads
gaitopt_gtest_tests(map_sweep_test quick FILTER -${_threaded})
gaitopt_gtest_tests(map_sweep_test quick PROCESSORS 2 FILTER ${_threaded})
gaitopt_gtest(map_process_sweep_test process_sweep_test.cc LIBS gaitopt_map LABEL quick PROCESSORS 2)
if(GAITOPT_HAVE_MPI AND MPIEXEC_EXECUTABLE)
  add_subdirectory(mpi)
endif()
