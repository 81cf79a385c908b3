# MuJoCo replay of optimised gaits.
add_library(sim replay.cc)
target_include_directories(sim PUBLIC ${PROJECT_SOURCE_DIR})
target_compile_definitions(sim PRIVATE GAITOPT_MODEL_DIR="${PROJECT_SOURCE_DIR}/models")
target_link_libraries(sim PUBLIC gaitopt_optimize PRIVATE mujoco::mujoco gaitopt_warnings)
