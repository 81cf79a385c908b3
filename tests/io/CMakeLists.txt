# io/: the gait file. Its fixture (a solve on two grids) is computed once for the whole program, so
# the program runs as one ctest test.
gaitopt_gtest(io_gait_file_test gait_file_test.cc LIBS gaitopt_io LABEL quick ONE_TEST)
