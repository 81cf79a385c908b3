include(GoogleTest)

# One test program per source file of optimizer/, as MuJoCo mirrors src/ in test/.
foreach(name stance_test gradient_test collisional_test solve_test gait_file_test)
  add_executable(optimizer_${name} optimizer/${name}.cc)
  target_link_libraries(optimizer_${name} PRIVATE optimizer Boost::headers GTest::gtest_main gaitopt_warnings)
  gtest_discover_tests(optimizer_${name} DISCOVERY_TIMEOUT 30)
endforeach()

# The CLI as a user runs it: exit status, the one-line error, and no file left behind.
function(gaitopt_cli_test name expect_status expect_regex)
  add_test(NAME cli.${name}
           COMMAND ${CMAKE_COMMAND} -DGAITOPT=$<TARGET_FILE:gaitopt> -DEXPECT_STATUS=${expect_status}
                   -DEXPECT_FILE=${GAITOPT_EXPECT_FILE}
                   "-DEXPECT_REGEX=${expect_regex}" -DWORK_DIR=${CMAKE_CURRENT_BINARY_DIR}/cli/${name}
                   "-DARGS=${ARGN}" -P ${CMAKE_CURRENT_SOURCE_DIR}/cli_check.cmake)
endfunction()

set(ok --step 0.5 -o gait.json)
gaitopt_cli_test(speed_nan 2 "speed = nan" optimize --speed nan ${ok})
gaitopt_cli_test(speed_inf 2 "speed = inf" optimize --speed inf ${ok})
gaitopt_cli_test(speed_zero 2 "speed = 0" optimize --speed 0 ${ok})
gaitopt_cli_test(speed_negative 2 "speed = -1" optimize --speed -1 ${ok})
gaitopt_cli_test(speed_not_a_number 2 "speed" optimize --speed fast ${ok})
gaitopt_cli_test(step_too_long 2 "step = 2.5" optimize --speed 1 --step 2.5 -o gait.json)
gaitopt_cli_test(step_zero 2 "step = 0" optimize --speed 1 --step 0 -o gait.json)
gaitopt_cli_test(knots_one 2 "N = 1" optimize --speed 1 ${ok} --knots 1)
gaitopt_cli_test(knots_mixed 2 "N = 0" optimize --speed 1 ${ok} --knots 8,0,16)
gaitopt_cli_test(starts_zero 2 "starts = 0" optimize --speed 1 ${ok} --starts 0)
gaitopt_cli_test(force_max_negative 2 "force-max = -5" optimize --speed 1 ${ok} --force-max -5)
gaitopt_cli_test(min_stance_negative 2 "min-stance = -0.1" optimize --speed 1 ${ok} --min-stance -0.1)
gaitopt_cli_test(unknown_flag 2 "bogus" optimize --speed 1 ${ok} --bogus 3)
gaitopt_cli_test(missing_step 2 "step" optimize --speed 1 -o gait.json)
gaitopt_cli_test(no_subcommand 2 "subcommand" )
gaitopt_cli_test(unwritable_output 2 "does not exist" optimize --speed 1 --step 0.5 -o missing/dir/gait.json)
gaitopt_cli_test(help 0 "--speed" optimize --help)
set(GAITOPT_EXPECT_FILE gait.json)
gaitopt_cli_test(small_solve 0 "status +converged" optimize --speed 0.5 --step 0.5 --knots 6 --starts 1 -o gait.json)
set(GAITOPT_EXPECT_FILE "")
gaitopt_cli_test(infeasible_bound 3 "status +infeasible.*cost C +none" optimize --speed 0.5 --step 0.5 --knots 8 --starts 2 --force-max 0.5)
