# gaitopt map under MPI (issue 14): the scheduling rank and the solving threads of every rank.
add_library(gaitopt_mpi mpi_sweep.cc)
target_include_directories(gaitopt_mpi PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(gaitopt_mpi PUBLIC optimizer PRIVATE MPI::MPI_CXX Threads::Threads gaitopt_warnings)
