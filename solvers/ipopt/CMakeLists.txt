# IPOPT (Debian coinor-libipopt-dev 3.11.9, MUMPS) on the sparse multiple-shooting transcription:
# the TNLP adapter with our own recheck, the stall judge, and IPOPT as an ExternalSolver.
add_library(gaitopt_ipopt force_scaling.cc ipopt_external_solver.cc ipopt_options.cc ipopt_solver.cc newton_decrease.cc)
target_link_libraries(gaitopt_ipopt PUBLIC gaitopt_solvers PRIVATE PkgConfig::IPOPT gaitopt_warnings)
