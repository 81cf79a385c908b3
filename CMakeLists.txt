cmake_minimum_required(VERSION 3.22)
project(gaitopt VERSION 0.1.0 LANGUAGES CXX)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# Every dependency is a Debian 12 package (scripts/install-deps.sh).
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(NLopt 2.7 REQUIRED)
find_package(Boost 1.74 REQUIRED)
find_package(CLI11 2.1 REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(Threads REQUIRED)
find_package(mujoco 2.2 REQUIRED)
# Debian's mujocoConfig.cmake (2.2.2-3) lists /usr/include/libqhull_r/, which the package does not
# install, among the target's include directories; CMake then refuses to generate. Drop it.
get_target_property(_mujoco_includes mujoco::mujoco INTERFACE_INCLUDE_DIRECTORIES)
list(FILTER _mujoco_includes EXCLUDE REGEX "libqhull_r")
set_target_properties(mujoco::mujoco PROPERTIES INTERFACE_INCLUDE_DIRECTORIES "${_mujoco_includes}")

# Our own code is warning-free at these levels; third-party headers come in as SYSTEM.
add_library(gaitopt_warnings INTERFACE)
target_compile_options(gaitopt_warnings INTERFACE -Wall -Wextra -Wpedantic)

# Build provenance (git revision, compiler), regenerated at every build but rewritten only on change.
add_custom_target(gaitopt_build_info
  COMMAND ${CMAKE_COMMAND} -DSOURCE_DIR=${CMAKE_SOURCE_DIR} -DOUTPUT=${CMAKE_BINARY_DIR}/generated/build_info.h
          "-DCXX_COMPILER=${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION}" -P ${CMAKE_SOURCE_DIR}/cmake/build_info.cmake
  BYPRODUCTS ${CMAKE_BINARY_DIR}/generated/build_info.h
  VERBATIM
  COMMENT "Recording the git revision")

# IPOPT (Debian coinor-libipopt-dev 3.11.9 with MUMPS) for solvers/ipopt/, IPOPT on the sparse
# multiple-shooting form. Optional: without it everything else builds and the IPOPT tests are not built.
option(GAITOPT_IPOPT "Build the IPOPT solver of the sparse multiple-shooting transcription (solvers/ipopt/)" ON)
set(GAITOPT_HAVE_IPOPT OFF)
if(GAITOPT_IPOPT)
  find_package(PkgConfig)
  if(PkgConfig_FOUND)
    pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
  endif()
  if(IPOPT_FOUND)
    set(GAITOPT_HAVE_IPOPT ON)
  else()
    message(WARNING "IPOPT (pkg-config 'ipopt', Debian coinor-libipopt-dev) not found: ipopt/ and its tests are not built")
  endif()
endif()

# Open MPI (Debian libopenmpi-dev, openmpi-bin) for `gaitopt map` under mpirun or srun (map/mpi/). Optional: without it `gaitopt map` runs on one machine's threads, as it does anyway
# when not started by mpirun.
option(GAITOPT_MPI "Build gaitopt map's MPI sweep (map/mpi/)" ON)
set(GAITOPT_HAVE_MPI OFF)
if(GAITOPT_MPI)
  find_package(MPI COMPONENTS CXX)
  if(MPI_CXX_FOUND)
    set(GAITOPT_HAVE_MPI ON)
  else()
    message(WARNING "MPI (Debian libopenmpi-dev) not found: gaitopt map is built without MPI")
  endif()
endif()

# The Python package (python/): pybind11 (Debian pybind11-dev) on Debian's python3
# (python3-dev; python3-numpy at run time). Optional: without it the rest builds and the Python
# tests report that they are skipped.
# The figures and the Python package use Debian's interpreter, to which Debian's matplotlib, NumPy
# and pytest belong, not whatever python3 comes first on PATH.
set(GAITOPT_PYTHON /usr/bin/python3 CACHE FILEPATH "Python with matplotlib, for the figures and the Python package")
option(GAITOPT_PYTHON_BINDINGS "Build the Python package gaitopt (python/)" ON)
set(GAITOPT_HAVE_PYTHON OFF)
if(GAITOPT_PYTHON_BINDINGS)
  set(Python_EXECUTABLE ${GAITOPT_PYTHON})
  find_package(Python 3.9 COMPONENTS Interpreter Development.Module)
  if(Python_FOUND)
    set(PYBIND11_FINDPYTHON ON)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  if(Python_FOUND AND pybind11_FOUND)
    set(GAITOPT_HAVE_PYTHON ON)
    # Our static libraries link into the extension module, a shared object.
    set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  else()
    message(WARNING "pybind11 (Debian pybind11-dev) or the headers of ${GAITOPT_PYTHON} (python3-dev) not found: the Python package is not built")
  endif()
endif()

# One library per concept, each above the ones it uses (README, "Layout").
add_subdirectory(util)
add_subdirectory(model)
add_subdirectory(transcription)
add_subdirectory(solvers)
add_subdirectory(analytic)
add_subdirectory(optimize)
add_subdirectory(io)
add_subdirectory(map)
add_subdirectory(sim)
add_subdirectory(render)
add_subdirectory(app)
add_subdirectory(cli)
if(GAITOPT_HAVE_PYTHON)
  add_subdirectory(python)
endif()

include(CTest)
if(BUILD_TESTING)
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

option(GAITOPT_BENCHMARKS "Build the Google Benchmark programs in bench/" ON)
if(GAITOPT_BENCHMARKS)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
