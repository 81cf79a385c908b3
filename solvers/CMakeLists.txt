# The NLP solvers: NLopt's SLSQP on the paper's transcription, and (optional) IPOPT on the sparse one.
add_library(gaitopt_solvers slsqp.cc)
target_link_libraries(gaitopt_solvers PUBLIC gaitopt_transcription gaitopt_util PRIVATE NLopt::nlopt gaitopt_warnings)
if(GAITOPT_HAVE_IPOPT)
  add_subdirectory(ipopt)
endif()
