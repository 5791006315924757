cmake_minimum_required(VERSION 3.25)
project(switchyard VERSION 0.1.0 DESCRIPTION "Mode switching synthesis for reachability specifications" LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

option(SWITCHYARD_WERROR "Treat warnings as errors" OFF)
option(SWITCHYARD_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SWITCHYARD_BUILD_TESTS "Build the doctest suites" ON)
option(SWITCHYARD_BUILD_BENCH "Build the benchmark program" ON)
option(SWITCHYARD_BUILD_APPS "Build the switchyard command line and the helicopter example" ON)
option(SWITCHYARD_BUILD_RENDER "Build the render module (Cairo, OSMesa, Graphviz)" ON)
option(SWITCHYARD_MIMALLOC "Link the command line and the bench program with mimalloc (not the libraries)" ON)

include(GNUInstallDirs)
include(cmake/SwitchyardWarnings.cmake)

# --- dependencies (all from Debian 12) -------------------------------------------------------
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(Boost 1.74 REQUIRED)
find_package(fmt REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(CLP REQUIRED IMPORTED_TARGET clp)
find_package(TBB REQUIRED)
find_package(tomlplusplus REQUIRED)        # graph: mode library files
find_package(nlohmann_json 3.10 REQUIRED)  # graph: JSON export
if(SWITCHYARD_BUILD_APPS)
  find_package(CLI11 REQUIRED)
endif()
# The executables' allocator. A graph build of a large library makes millions of small,
# short-lived allocations from two threads; glibc's malloc spends a fifth of the time there
# (docs/graph.md, Scale). The libraries do not link it: an embedding program keeps its own.
# Not with the sanitizers, which replace malloc themselves.
if(SWITCHYARD_MIMALLOC AND NOT SWITCHYARD_SANITIZE)
  find_package(mimalloc 2.0 REQUIRED CONFIG)
  set(SWITCHYARD_ALLOCATOR mimalloc)
else()
  set(SWITCHYARD_ALLOCATOR "")
endif()
if(SWITCHYARD_BUILD_RENDER)
  pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
  pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
  pkg_check_modules(GVC REQUIRED IMPORTED_TARGET libgvc libcgraph)
endif()

# --- modules: sets <- reach <- model <- graph, sets <- render, supervisor <- graph, apps use all ---------------------------
add_subdirectory(supervisor)  # the on-line supervisor: the standard library only
add_subdirectory(sets)
add_subdirectory(reach)
add_subdirectory(model)     # plant and controller -> SetpointMode (sets, reach)
add_subdirectory(graph)
if(SWITCHYARD_BUILD_RENDER)
  add_subdirectory(render)
endif()
if(SWITCHYARD_BUILD_APPS)
  add_subdirectory(apps)
endif()
# The Python module (python/, docs/python.md): built when pybind11 and numpy are found for the
# interpreter CMake finds (run.sh passes Debian's: -DPython3_EXECUTABLE=/usr/bin/python3).
find_package(Python3 3.9 COMPONENTS Interpreter Development.Module NumPy)
if(Python3_FOUND)
  find_package(pybind11 2.6 CONFIG QUIET)
endif()
# Not with the sanitizers: an instrumented extension needs the sanitizer runtime preloaded into Python.
if(Python3_Interpreter_FOUND AND Python3_Development.Module_FOUND AND Python3_NumPy_FOUND AND pybind11_FOUND
   AND NOT SWITCHYARD_SANITIZE)
  set(SWITCHYARD_PYTHON_DEFAULT ON)
else()
  set(SWITCHYARD_PYTHON_DEFAULT OFF)
endif()
option(SWITCHYARD_BUILD_PYTHON "Build the Python module switchyard (pybind11, numpy)" ${SWITCHYARD_PYTHON_DEFAULT})
if(SWITCHYARD_BUILD_TESTS)
  enable_testing()
  find_package(doctest REQUIRED)
  add_subdirectory(tests)
endif()
if(SWITCHYARD_BUILD_PYTHON)
  if(NOT pybind11_FOUND OR NOT Python3_NumPy_FOUND)
    message(FATAL_ERROR "SWITCHYARD_BUILD_PYTHON needs pybind11 and numpy for ${Python3_EXECUTABLE} (Debian: pybind11-dev python3-dev python3-numpy)")
  endif()
  add_subdirectory(python)
endif()

# --- install and export: find_package(switchyard CONFIG REQUIRED) ---------------------------
include(CMakePackageConfigHelpers)
install(EXPORT switchyardTargets NAMESPACE switchyard:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/switchyard)
configure_package_config_file(cmake/switchyardConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/switchyardConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/switchyard)
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/switchyardConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/switchyardConfig.cmake
              ${CMAKE_CURRENT_BINARY_DIR}/switchyardConfigVersion.cmake
        DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/switchyard)
