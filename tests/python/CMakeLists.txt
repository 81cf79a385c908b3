# The Python package (issue 15), by pytest on the build tree's package, against this build's CLI;
# the examples as a user runs them. Without the package (GAITOPT_PYTHON_BINDINGS off, or pybind11
# or python3-dev missing), or without the modules the tests import, each reports itself skipped.
# Each test works in its own directory work/NAME of this folder's build tree: pytest's tmp_path
# under --basetemp there (not the shared /tmp/pytest-of-USER), the examples run there.
if(GAITOPT_HAVE_PYTHON)
  execute_process(COMMAND ${GAITOPT_PYTHON} -c "import numpy, pytest, matplotlib" RESULT_VARIABLE _python_test_modules
                  OUTPUT_QUIET ERROR_QUIET)
  if(NOT _python_test_modules EQUAL 0)
    set(_python_skip "skipped: ${GAITOPT_PYTHON} lacks NumPy, pytest or matplotlib (python3-numpy, python3-pytest, python3-matplotlib)")
  endif()
else()
  set(_python_skip "skipped: this build has no Python package (GAITOPT_PYTHON_BINDINGS=OFF, or pybind11-dev or python3-dev missing)")
endif()
# python.api_quick: the calls that need no solve (the analytic gaits, the boundaries, bad
# arguments), the quick tier's test of the package; python.api the rest of test_api.py.
set(_api_quick "collisional_gives or boundaries_give or bad_arguments or wrong_types or every_cli_flag or errors_name or missing_gait_file")
foreach(name api_quick api interrupt tendon examples)
  if(NOT _python_skip)
    gaitopt_test_dir(_work python.${name})
    if(name STREQUAL "examples")
      add_test(NAME python.examples COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/examples_test.sh
                                            ${GAITOPT_PYTHON} ${PROJECT_SOURCE_DIR}/examples ${_work})
    else()
      set(_file ${name})
      set(_select)
      if(name STREQUAL "api_quick")
        set(_file api)
        set(_select -k "${_api_quick}")
      elseif(name STREQUAL "api")
        set(_select -k "not (${_api_quick})")
      endif()
      add_test(NAME python.${name} COMMAND ${GAITOPT_PYTHON} -m pytest -q -p no:cacheprovider --basetemp=${_work}/pytest
                                           ${_select} ${CMAKE_CURRENT_SOURCE_DIR}/test_${_file}.py)
    endif()
    set_tests_properties(python.${name} PROPERTIES ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;GAITOPT=$<TARGET_FILE:gaitopt>;PYTHONDONTWRITEBYTECODE=1")
  else()
    add_test(NAME python.${name} COMMAND sh -c "echo '${_python_skip}'; exit 77")
    set_tests_properties(python.${name} PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endforeach()
set_tests_properties(python.api_quick PROPERTIES LABELS quick)
# The package's solves and maps run on 2 threads (jobs=2) or every core (the default jobs=None).
set_tests_properties(python.api python.interrupt python.examples PROPERTIES LABELS slow PROCESSORS 2)
