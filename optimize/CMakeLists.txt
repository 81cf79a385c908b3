# The paper's Methods: starts, multi-start over grids, refinement, extrapolation, the answer.
add_library(gaitopt_optimize answer.cc basins.cc classify.cc extrapolation.cc free_step.cc multistart.cc
            refine.cc starts.cc warnings.cc)
target_link_libraries(gaitopt_optimize PUBLIC gaitopt_solvers gaitopt_analytic PRIVATE Boost::headers gaitopt_warnings)
