# The Python package `switchyard` (docs/python.md): the extension module _switchyard (pybind11,
# over the public C++ API) and the pure-Python files around it, assembled in
# ${PROJECT_BINARY_DIR}/python/switchyard so that PYTHONPATH=build/python imports it.
set(SWITCHYARD_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)

pybind11_add_module(switchyard_python MODULE src/module.cpp src/errors.cpp src/sets.cpp src/library.cpp src/tube.cpp src/analyses.cpp
  src/model.cpp src/explain.cpp src/store.cpp src/paper.cpp)
set_target_properties(switchyard_python PROPERTIES OUTPUT_NAME _switchyard
  LIBRARY_OUTPUT_DIRECTORY ${SWITCHYARD_PYTHON_DIR}/switchyard)
target_link_libraries(switchyard_python PRIVATE switchyard::graph fmt::fmt switchyard_flags)
# paper(): the helicopter and figure application libraries, when they are built (static,
# compiled position-independent for this module).
if(TARGET switchyard_helicopter)
  target_link_libraries(switchyard_python PRIVATE switchyard_helicopter)
  target_compile_definitions(switchyard_python PRIVATE SWITCHYARD_HAVE_HELICOPTER=1)
endif()
if(TARGET switchyard_figures)
  target_link_libraries(switchyard_python PRIVATE switchyard_figures)
  target_compile_definitions(switchyard_python PRIVATE SWITCHYARD_HAVE_FIGURES=1)
endif()

# The pure-Python files, copied by the build (target switchyard_python_files, part of `all`).
file(GLOB SWITCHYARD_PY_FILES CONFIGURE_DEPENDS RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/switchyard
  ${CMAKE_CURRENT_SOURCE_DIR}/switchyard/*.py)
set(copied)
foreach(f IN LISTS SWITCHYARD_PY_FILES)
  add_custom_command(OUTPUT ${SWITCHYARD_PYTHON_DIR}/switchyard/${f}
    COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/switchyard/${f} ${SWITCHYARD_PYTHON_DIR}/switchyard/${f}
    DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/switchyard/${f} VERBATIM)
  list(APPEND copied ${SWITCHYARD_PYTHON_DIR}/switchyard/${f})
endforeach()
add_custom_target(switchyard_python_files ALL DEPENDS ${copied})
add_dependencies(switchyard_python switchyard_python_files)

# Installed into the prefix's Python package folder: Debian's layout (lib/python3/dist-packages
# under /usr, lib/python3.X/dist-packages under other prefixes) when the interpreter is
# Debian's, else lib/python3.X/site-packages. Override with -DSWITCHYARD_PYTHON_INSTALL_DIR=.
execute_process(COMMAND ${Python3_EXECUTABLE} -c "import sysconfig; print('deb_system' in sysconfig.get_scheme_names())"
  OUTPUT_VARIABLE _sy_debian OUTPUT_STRIP_TRAILING_WHITESPACE)
set(_sy_pyver python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR})
if(_sy_debian STREQUAL "True" AND CMAKE_INSTALL_PREFIX STREQUAL "/usr")
  set(_sy_pydir lib/python3/dist-packages)
elseif(_sy_debian STREQUAL "True")
  set(_sy_pydir lib/${_sy_pyver}/dist-packages)
else()
  set(_sy_pydir lib/${_sy_pyver}/site-packages)
endif()
set(SWITCHYARD_PYTHON_INSTALL_DIR ${_sy_pydir} CACHE STRING "Where cmake --install puts the Python package (relative to the prefix)")
install(TARGETS switchyard_python LIBRARY DESTINATION ${SWITCHYARD_PYTHON_INSTALL_DIR}/switchyard)
foreach(f IN LISTS SWITCHYARD_PY_FILES)
  install(FILES switchyard/${f} DESTINATION ${SWITCHYARD_PYTHON_INSTALL_DIR}/switchyard)
endforeach()

# pytest suites, one ctest test per file, with the interpreter CMake found (the one the module
# was built for). They compare the bindings with the command line on the same inputs.
if(SWITCHYARD_BUILD_TESTS)
  file(GLOB SWITCHYARD_PY_TESTS CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/tests/test_*.py)
  foreach(t IN LISTS SWITCHYARD_PY_TESTS)
    get_filename_component(name ${t} NAME_WE)
    string(REPLACE "test_" "python_" name ${name})
    add_test(NAME ${name} COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${t})
    set(env "PYTHONPATH=${SWITCHYARD_PYTHON_DIR}" "MPLBACKEND=Agg" "MPLCONFIGDIR=${PROJECT_BINARY_DIR}/python/mplconfig"
      "SWITCHYARD_SOURCE_DIR=${PROJECT_SOURCE_DIR}" "SWITCHYARD_TEST_OUT=${PROJECT_BINARY_DIR}/python/test-output")
    if(TARGET switchyard)
      list(APPEND env "SWITCHYARD_CLI=$<TARGET_FILE:switchyard>")
    endif()
    set_tests_properties(${name} PROPERTIES LABELS "unit;python" ENVIRONMENT "${env}")
  endforeach()
endif()
