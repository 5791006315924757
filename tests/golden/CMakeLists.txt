# Golden graph results (golden.cmake): one test per library (label unit), each regenerating its
# graph JSON and comparing it byte for byte with the checked-in file: the helicopter,
# examples/three-modes.toml, five 50-mode synthetic libraries and six modes of the 500-mode seed 3
# whose pairs reach the NotProduct search (not-product-synth500-seed3.toml). The target update_goldens
# rewrites every checked-in file from this build (tests/golden/update.sh runs it).
if(NOT TARGET switchyard)
  return()
endif()
add_executable(golden_diff golden_diff.cpp)
target_link_libraries(golden_diff PRIVATE switchyard_flags)
set(golden_cases three-modes not-product-synth500-seed3 synth50-seed1 synth50-seed2 synth50-seed3 synth50-seed4 synth50-seed5)
if(EXISTS ${PROJECT_SOURCE_DIR}/apps/helicopter/helicopter.toml)
  list(PREPEND golden_cases helicopter)
endif()
set(golden_args -DSY=$<TARGET_FILE:switchyard> -DDIFF=$<TARGET_FILE:golden_diff> -DSRC=${PROJECT_SOURCE_DIR}
  -DOUT=${CMAKE_CURRENT_BINARY_DIR})
set(update_commands)
foreach(c IN LISTS golden_cases)
  add_test(NAME golden_${c}
    COMMAND ${CMAKE_COMMAND} ${golden_args} -DCASE=${c} -DMODE=check -P ${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake)
  set_tests_properties(golden_${c} PROPERTIES LABELS "unit;golden")
  list(APPEND update_commands
    COMMAND ${CMAKE_COMMAND} ${golden_args} -DCASE=${c} -DMODE=update -P ${CMAKE_CURRENT_SOURCE_DIR}/golden.cmake)
endforeach()
add_custom_target(update_goldens ${update_commands}
  DEPENDS switchyard golden_diff
  COMMENT "rewriting tests/golden/ from this build (say why in the commit message)"
  VERBATIM)
