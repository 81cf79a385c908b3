# The transcriptions: solver-agnostic NLPs of the discretised problem (the paper's single shooting;
# the sparse multiple shooting with its exact Hessian), always built.
add_library(gaitopt_transcription interval_hessian.cc interval_hessian_forward.cc multiple_shooting.cc shooting_vectors.cc single_shooting.cc)
target_link_libraries(gaitopt_transcription PUBLIC gaitopt_model PRIVATE gaitopt_warnings)
