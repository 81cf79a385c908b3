# The gait file (docs/gait-file.md): written from a result, read back and rechecked.
add_library(gaitopt_io gait_file.cc gait_file_read.cc json_fields.cc)
target_link_libraries(gaitopt_io PUBLIC gaitopt_optimize nlohmann_json::nlohmann_json PRIVATE gaitopt_warnings)
