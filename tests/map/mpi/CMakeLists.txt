# RunSweepsOnRanks itself on 2 ranks: the threaded sweep's cells, and a cell that throws on a rank.
# Its own main (MPI's session around GoogleTest's), so one ctest test under mpirun.
add_executable(map_mpi_sweep_test mpi_sweep_test.cc)
target_link_libraries(map_mpi_sweep_test PRIVATE gaitopt_mpi MPI::MPI_CXX GTest::gtest gaitopt_warnings)
set(_tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp/map_mpi_sweep_test)
file(MAKE_DIRECTORY ${_tmp})
add_test(NAME mpi.sweep_on_two_ranks COMMAND ${MPIEXEC_EXECUTABLE} ${MPIEXEC_NUMPROC_FLAG} 2 ${MPIEXEC_PREFLAGS}
                                             $<TARGET_FILE:map_mpi_sweep_test> ${MPIEXEC_POSTFLAGS})
# As root Open MPI needs these; 2 ranks on 1 core need oversubscription. Both ranks read the same
# TEST_TMPDIR (rank 0 makes the files there).
set_tests_properties(
  mpi.sweep_on_two_ranks
  PROPERTIES LABELS quick PROCESSORS 2
             ENVIRONMENT
             "OMPI_ALLOW_RUN_AS_ROOT=1;OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1;OMPI_MCA_rmaps_base_oversubscribe=1;TEST_TMPDIR=${_tmp}/")
