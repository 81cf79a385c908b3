# MuJoCo replay of optimised gaits: the model (loading and its check), the per-replay workspace and
# MuJoCo's hooks, one gait step, the replay, its Floquet analysis and its warnings.
add_library(sim model.cc layout.cc workspace.cc step.cc replay.cc floquet.cc warnings.cc)
target_include_directories(sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(sim PRIVATE GAITOPT_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(sim PUBLIC gaitopt_optimize PRIVATE mujoco::mujoco gaitopt_warnings)
