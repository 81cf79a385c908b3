# app/: the command layer without the binary (arguments -> options -> problem, the map's ranges and
# folder check, Jobs, the error types), and the exit statuses as a user meets them.
gaitopt_gtest(app_commands_test commands_test.cc LIBS gaitopt_app LABEL quick)
# A failing environment (ffmpeg missing or failing, a folder gone at write time) is exit 1 with one
# line naming what failed and no file left; run refuses a DIR/map of another sweep before its first
# stage (exit 2), naming the flag, the folder unchanged.
gaitopt_test_dir(work exit_codes)
add_test(NAME cli.exit_codes COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/exit_codes_test.sh $<TARGET_FILE:gaitopt>
                                     ${fixture_gait} ${work})
set_tests_properties(cli.exit_codes PROPERTIES FIXTURES_REQUIRED gait_file LABELS slow PROCESSORS 2)
