include(GoogleTest)

# tests/ mirrors the code: one folder per library, one GoogleTest program per test source, the CLI
# as a user runs it in cli/ (with figures/ and scripts/ after it), the Python package in python/.
#
# Every test carries one of two LABELS: `quick` (ctest -L quick: at least one real test of every
# library, about a minute on two cores) or `slow` (the rest). A test that runs on more than one core
# (threads, --jobs 0 or > 1, MPI ranks) says so with PROCESSORS, so that ctest -j2 does not
# oversubscribe the machine. Every test writes only under its own directory of the build tree:
# gaitopt_test_dir() for the scripts, TEST_TMPDIR (GoogleTest's ::testing::TempDir()) per program.

# The directory of test NAME in the current folder's build tree, made at configure time, in VAR.
function(gaitopt_test_dir var name)
  set(dir ${CMAKE_CURRENT_BINARY_DIR}/work/${name})
  file(MAKE_DIRECTORY ${dir})
  set(${var} ${dir} PARENT_SCOPE)
endfunction()

# gaitopt_gtest(TARGET SOURCE LIBS lib... [LABEL quick|slow [PROCESSORS n] [ONE_TEST]])
# The test program TARGET from SOURCE, linked to LIBS and GoogleTest's main. With LABEL, every test
# in it is registered with that label: one ctest test per GoogleTest test (gtest_discover_tests),
# or with ONE_TEST the whole program as one ctest test named TARGET (for programs whose tests share
# an expensive fixture that each process would otherwise compute again). Without LABEL, register
# its tests with gaitopt_gtest_tests.
function(gaitopt_gtest target source)
  cmake_parse_arguments(PARSE_ARGV 2 arg "ONE_TEST" "LABEL;PROCESSORS" "LIBS")
  add_executable(${target} ${source})
  target_link_libraries(${target} PRIVATE ${arg_LIBS} GTest::gtest_main gaitopt_warnings)
  # Distinct per program; the tests of one program write distinct names (checked when added).
  set(tmp ${CMAKE_CURRENT_BINARY_DIR}/tmp/${target})
  file(MAKE_DIRECTORY ${tmp})
  set_property(TARGET ${target} PROPERTY GAITOPT_TEST_TMPDIR ${tmp})
  if(arg_LABEL)
    set(processors)
    if(arg_PROCESSORS)
      set(processors PROCESSORS ${arg_PROCESSORS})
    endif()
    if(arg_ONE_TEST)
      add_test(NAME ${target} COMMAND ${target})
      set_tests_properties(${target} PROPERTIES LABELS ${arg_LABEL} ENVIRONMENT TEST_TMPDIR=${tmp}/ ${processors})
    else()
      gaitopt_gtest_tests(${target} ${arg_LABEL} ${processors})
    endif()
  endif()
endfunction()

# gaitopt_gtest_tests(TARGET quick|slow [PROCESSORS n] [FILTER gtest-filter])
# Registers the tests of TARGET that FILTER selects (GoogleTest's --gtest_filter syntax; all without
# it), one ctest test each, with the label and processor count given.
function(gaitopt_gtest_tests target label)
  cmake_parse_arguments(PARSE_ARGV 2 arg "" "PROCESSORS;FILTER" "")
  get_property(tmp TARGET ${target} PROPERTY GAITOPT_TEST_TMPDIR)
  set(properties LABELS ${label} ENVIRONMENT TEST_TMPDIR=${tmp}/)
  if(arg_PROCESSORS)
    list(APPEND properties PROCESSORS ${arg_PROCESSORS})
  endif()
  set(filter)
  if(arg_FILTER)
    set(filter TEST_FILTER ${arg_FILTER})
  endif()
  gtest_discover_tests(${target} DISCOVERY_TIMEOUT 30 ${filter} PROPERTIES ${properties})
endfunction()

# The libraries, lowest first.
add_subdirectory(model)
add_subdirectory(transcription)
if(GAITOPT_HAVE_IPOPT)
  add_subdirectory(solvers/ipopt)
endif()
add_subdirectory(analytic)
add_subdirectory(optimize)
add_subdirectory(io)
add_subdirectory(map)
add_subdirectory(sim)
add_subdirectory(render)
# The program: the CLI checks (the command layer, app/, through cli/main.cc), the figures and
# scripts, the Python package.
# cli/ makes the fixture gait once (cli.make_fixture_gait, fixture gait_file); figures/ reads it too.
set(fixture_gait ${CMAKE_CURRENT_BINARY_DIR}/cli/fixture/gait.json)
set(data ${CMAKE_CURRENT_SOURCE_DIR}/cli/data)
add_subdirectory(cli)
add_subdirectory(app)
add_subdirectory(figures)
add_subdirectory(scripts)
add_subdirectory(python)

# The fixed runs (tests/fixed_runs/): every output of a fixed set of runs, less provenance and
# timings, identical to the record expected.sha256, byte for byte. A change that moves code must
# leave them as they are; one that changes a result updates the record and says why in its commit.
if(GAITOPT_HAVE_IPOPT)
  set(_fixed_solvers "slsqp ipopt")
else()
  set(_fixed_solvers "slsqp")
endif()
add_test(NAME fixed_runs
         COMMAND sh -c "GAITOPT_PYTHON=${GAITOPT_PYTHON} bash ${CMAKE_CURRENT_SOURCE_DIR}/fixed_runs/fixed_runs.sh $<TARGET_FILE:gaitopt> ${CMAKE_CURRENT_BINARY_DIR}/fixed_runs/out '${_fixed_solvers}' >/dev/null 2>&1; cat ${CMAKE_CURRENT_BINARY_DIR}/fixed_runs/out/blas.err 2>/dev/null; ${GAITOPT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/fixed_runs/normalize.py ${CMAKE_CURRENT_BINARY_DIR}/fixed_runs/out --expected ${CMAKE_CURRENT_SOURCE_DIR}/fixed_runs/expected.sha256")
set_tests_properties(fixed_runs PROPERTIES PROCESSORS 2 LABELS slow)
