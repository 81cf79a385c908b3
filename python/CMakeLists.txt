# The Python package `gaitopt` (issue 15): the extension module _gaitopt, pybind11 over the
# libraries and the subcommands' code (cli/), and the package's Python layer in gaitopt/.
# The package is assembled in the build tree at ${CMAKE_CURRENT_BINARY_DIR}/gaitopt, importable
# with PYTHONPATH=build/python, and `cmake --install` copies it into the prefix's site-packages.
# NO_EXTRAS: no link-time optimisation (its serial-compilation warning) and no stripping.
pybind11_add_module(_gaitopt MODULE NO_EXTRAS gaitopt_module.cc)
target_link_libraries(_gaitopt PRIVATE gaitopt_app gaitopt_warnings)
set_target_properties(_gaitopt PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/gaitopt)

# The Python sources, copied next to the module at every build so that edits reach the build tree.
set(GAITOPT_PYTHON_SOURCES __init__.py _gait.py _map.py)
set(_copied)
foreach(source ${GAITOPT_PYTHON_SOURCES})
  add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/gaitopt/${source}
                     COMMAND ${CMAKE_COMMAND} -E copy_if_different ${CMAKE_CURRENT_SOURCE_DIR}/gaitopt/${source}
                             ${CMAKE_CURRENT_BINARY_DIR}/gaitopt/${source}
                     DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/gaitopt/${source})
  list(APPEND _copied ${CMAKE_CURRENT_BINARY_DIR}/gaitopt/${source})
endforeach()
add_custom_target(gaitopt_python ALL DEPENDS ${_copied} _gaitopt)

# `cmake --install build --prefix P` puts the package where Debian's interpreter looks for a
# prefix's packages: P/lib/python3.X/site-packages for the user's prefix (~/.local, site.USER_BASE),
# P/lib/python3.X/dist-packages for any other (/usr/local: Debian's posix_local scheme). Set
# GAITOPT_PYTHON_INSTALL_DIR (relative to the prefix) to choose another.
set(GAITOPT_PYTHON_INSTALL_DIR "" CACHE STRING "Where under the install prefix the gaitopt package goes (empty: as Debian's python3 looks)")
set(_sources)
foreach(source ${GAITOPT_PYTHON_SOURCES})
  list(APPEND _sources "${CMAKE_CURRENT_SOURCE_DIR}/gaitopt/${source}")
endforeach()
install(CODE "
  set(_dir \"${GAITOPT_PYTHON_INSTALL_DIR}\")
  if(NOT _dir)
    set(_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/dist-packages)
    if(CMAKE_INSTALL_PREFIX STREQUAL \"\$ENV{HOME}/.local\")
      set(_dir lib/python${Python_VERSION_MAJOR}.${Python_VERSION_MINOR}/site-packages)
    endif()
  endif()
  file(INSTALL DESTINATION \"\${CMAKE_INSTALL_PREFIX}/\${_dir}/gaitopt\" TYPE FILE
       FILES \"$<TARGET_FILE:_gaitopt>\" ${_sources})
")
