# io/: the gait file.
gaitopt_gtest(io_gait_file_test gait_file_test.cc LIBS gaitopt_io LABEL quick)
