# The cluster prediction from a map's cells (scripts/map_schedule.py) against schedules worked by
# hand. Its temporary directory (Python's tempfile) under this test's own directory.
gaitopt_test_dir(_work scripts.map_schedule)
add_test(NAME scripts.map_schedule COMMAND ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/map_schedule_test.py)
set_tests_properties(scripts.map_schedule PROPERTIES LABELS quick ENVIRONMENT TMPDIR=${_work})
