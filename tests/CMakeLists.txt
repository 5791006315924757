# One doctest executable per module. Test cases in the doctest suite "long" (randomized
# property runs with >= 10^4 instances) run under the ctest label `long`; the default
# `ctest -LE long` stays fast.
add_library(switchyard_doctest_main OBJECT doctest_main.cpp)
target_link_libraries(switchyard_doctest_main PUBLIC doctest::doctest)

function(switchyard_test_suite name)
  cmake_parse_arguments(T "" "" "DEPS" ${ARGN})
  file(GLOB srcs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${name}/*.cpp)
  if(NOT srcs)
    return()
  endif()
  add_executable(${name}_tests ${srcs})
  target_link_libraries(${name}_tests PRIVATE switchyard_doctest_main doctest::doctest switchyard_flags ${T_DEPS})
  target_compile_definitions(${name}_tests PRIVATE SWITCHYARD_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    SWITCHYARD_BINARY_DIR="${PROJECT_BINARY_DIR}")
  add_test(NAME ${name} COMMAND ${name}_tests --test-suite-exclude=long --force-colors=0)
  set_tests_properties(${name} PROPERTIES LABELS unit)
  add_test(NAME ${name}_long COMMAND ${name}_tests --test-suite=long --force-colors=0)
  set_tests_properties(${name}_long PROPERTIES LABELS long)
  if(SWITCHYARD_SANITIZE)
    # Caches that fontconfig, Graphviz, Cairo and OSMesa keep for the process (tests/lsan.supp).
    set_tests_properties(${name} ${name}_long PROPERTIES
      ENVIRONMENT "LSAN_OPTIONS=suppressions=${CMAKE_CURRENT_SOURCE_DIR}/lsan.supp:print_suppressions=0")
  endif()
endfunction()

switchyard_test_suite(supervisor DEPS switchyard::supervisor)
switchyard_test_suite(sets DEPS switchyard::sets fmt::fmt)
switchyard_test_suite(reach DEPS switchyard::reach fmt::fmt)
switchyard_test_suite(model DEPS switchyard::model switchyard::graph fmt::fmt)
switchyard_test_suite(graph DEPS switchyard::graph fmt::fmt nlohmann_json::nlohmann_json)
cmake_language(EVAL CODE "if(TARGET switchyard_helicopter)\nswitchyard_test_suite(helicopter DEPS switchyard_helicopter fmt::fmt)\nendif()")
cmake_language(EVAL CODE "if(TARGET switchyard_figures)\nswitchyard_test_suite(figures DEPS switchyard_figures)\nendif()")
if(SWITCHYARD_BUILD_RENDER)
  switchyard_test_suite(render DEPS switchyard::render fmt::fmt PkgConfig::CAIRO)
endif()
if(SWITCHYARD_BUILD_APPS)
  # End-to-end tests of the apps live in tests/apps/CMakeLists.txt (they run the binaries).
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/apps/CMakeLists.txt)
    add_subdirectory(apps)
  endif()
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/golden/CMakeLists.txt)
    add_subdirectory(golden)
  endif()
endif()

# The exported C guards against the C++ supervisor (docs/supervisor.md): the system C compiler
# builds them in strict C99 and they must decide every test vector identically.
find_program(SWITCHYARD_SYSTEM_CC NAMES cc gcc clang)
if(SWITCHYARD_BUILD_APPS AND TARGET switchyard AND SWITCHYARD_SYSTEM_CC)
  set(sc ${CMAKE_CURRENT_SOURCE_DIR}/supervisor_c)
  add_test(NAME supervisor_c_helicopter_plan COMMAND ${CMAKE_COMMAND} -DSY=$<TARGET_FILE:switchyard> -DCC=${SWITCHYARD_SYSTEM_CC}
    -DLIB=${PROJECT_SOURCE_DIR}/apps/helicopter/helicopter.toml -DPLAN_FROM=hover -DPLAN_TO=ascend
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/supervisor_c/helicopter -DSRC=${sc} -P ${sc}/export_c.cmake)
  add_test(NAME supervisor_c_three_modes_graph COMMAND ${CMAKE_COMMAND} -DSY=$<TARGET_FILE:switchyard> -DCC=${SWITCHYARD_SYSTEM_CC}
    -DLIB=${PROJECT_SOURCE_DIR}/examples/three-modes.toml -DGRAPH=ON
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/supervisor_c/three-modes -DSRC=${sc} -P ${sc}/export_c.cmake)
  set_tests_properties(supervisor_c_helicopter_plan supervisor_c_three_modes_graph PROPERTIES LABELS "unit;cli")
  add_test(NAME supervisor_c_synth500_graph COMMAND ${CMAKE_COMMAND} -DSY=$<TARGET_FILE:switchyard> -DCC=${SWITCHYARD_SYSTEM_CC}
    -DSYNTH=500 -DLIB=${CMAKE_CURRENT_BINARY_DIR}/supervisor_c/synth500.toml -DGRAPH=ON
    -DOUT=${CMAKE_CURRENT_BINARY_DIR}/supervisor_c/synth500 -DSRC=${sc} -P ${sc}/export_c.cmake)
  set_tests_properties(supervisor_c_synth500_graph PROPERTIES LABELS "long;cli")
endif()
if(SWITCHYARD_BUILD_APPS AND TARGET switchyard AND SWITCHYARD_SYSTEM_CC)
  add_test(NAME supervisor_c_takeoff_example COMMAND ${CMAKE_COMMAND} -DSY=$<TARGET_FILE:switchyard> -DCC=${SWITCHYARD_SYSTEM_CC}
    -DLIB=${PROJECT_SOURCE_DIR}/apps/helicopter/helicopter.toml -DOUT=${CMAKE_CURRENT_BINARY_DIR}/supervisor_c/takeoff
    -DEXAMPLE=${PROJECT_SOURCE_DIR}/examples/supervisor-c -P ${CMAKE_CURRENT_SOURCE_DIR}/supervisor_c/takeoff_example.cmake)
  set_tests_properties(supervisor_c_takeoff_example PROPERTIES LABELS "unit;cli")
endif()
cmake_language(EVAL CODE "if(TARGET switchyard_car)\nswitchyard_test_suite(car DEPS switchyard_car fmt::fmt)\nendif()")
