# One golden graph result: the graph JSON (`switchyard graph LIB --json FILE`) of one library,
# compared byte for byte with the checked-in file (tests/golden/CMakeLists.txt lists the cases).
#
#   cmake -DSY=switchyard -DDIFF=golden_diff -DSRC=<source dir> -DOUT=<scratch dir> -DCASE=<case>
#         -DMODE=check|update -P golden.cmake
#
# CASE is `helicopter` (apps/helicopter/helicopter.toml), `three-modes` (examples/three-modes.toml),
# a library checked in as tests/golden/<case>.toml, or `synth<N>-seed<S>` (`switchyard synth
# --modes N --seed S`).
# check: writes the JSON into OUT/written and compares it with the golden one (golden_diff prints
# the first differing line and the JSON around it); for a synthetic library it first checks that
# the library itself is unchanged, so a change of the generator is told apart from a change of
# the analysis. update: rewrites the golden file of the case in tests/golden/.
# Storage: the small results as plain JSON (<case>.json); a synthetic library and its graph
# (2 MB of JSON at 50 modes, 40 kB compressed) as <case>.tar.xz with <case>.toml and <case>.json.
cmake_minimum_required(VERSION 3.20)
foreach(v SY SRC OUT CASE MODE)
  if(NOT DEFINED ${v})
    message(FATAL_ERROR "golden.cmake: -D${v}=... is required")
  endif()
endforeach()
set(GOLDEN ${SRC}/tests/golden)
set(W ${OUT}/written)
set(E ${OUT}/expected)
file(MAKE_DIRECTORY ${W} ${E})

function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "golden ${CASE}: `${ARGN}` failed with ${rc}\n${out}\n${err}")
  endif()
endfunction()

# --- the library and its graph, written into OUT/written ------------------------------------
set(archived OFF)
if(CASE STREQUAL "helicopter")
  set(lib ${SRC}/apps/helicopter/helicopter.toml)
elseif(CASE STREQUAL "three-modes")
  set(lib ${SRC}/examples/three-modes.toml)
elseif(EXISTS ${GOLDEN}/${CASE}.toml)
  set(lib ${GOLDEN}/${CASE}.toml)
elseif(CASE MATCHES "^synth([0-9]+)-seed([0-9]+)$")
  set(archived ON)
  set(lib ${W}/${CASE}.toml)
  file(REMOVE ${lib})
  run(${SY} synth --modes ${CMAKE_MATCH_1} --seed ${CMAKE_MATCH_2} --no-density -o ${lib})
else()
  message(FATAL_ERROR "golden.cmake: unknown case '${CASE}'")
endif()
file(REMOVE ${W}/${CASE}.json)
run(${SY} graph ${lib} --json ${W}/${CASE}.json)

if(MODE STREQUAL "update")
  if(archived)
    # Fixed member order and time stamps: the same results give the same archive bytes.
    execute_process(COMMAND ${CMAKE_COMMAND} -E tar cJf ${GOLDEN}/${CASE}.tar.xz --format=gnutar
                            "--mtime=2000-01-01 00:00:00 UTC" -- ${CASE}.toml ${CASE}.json
                    WORKING_DIRECTORY ${W} RESULT_VARIABLE rc)
    if(NOT rc EQUAL 0)
      message(FATAL_ERROR "golden ${CASE}: writing ${CASE}.tar.xz failed")
    endif()
  else()
    file(COPY_FILE ${W}/${CASE}.json ${GOLDEN}/${CASE}.json)
  endif()
  message(STATUS "golden ${CASE}: rewritten in ${GOLDEN} (say why in the commit message)")
  return()
endif()

if(NOT MODE STREQUAL "check" OR NOT DEFINED DIFF)
  message(FATAL_ERROR "golden.cmake: MODE must be check (with -DDIFF=golden_diff) or update")
endif()
set(hint "If the change is intended (results tighter and still sound), rewrite the goldens with "
         "`cmake --build <build dir> --target update_goldens` (or tests/golden/update.sh) and say why "
         "in the commit message.")
string(JOIN "" hint ${hint})
if(archived)
  file(REMOVE ${E}/${CASE}.toml ${E}/${CASE}.json)
  file(ARCHIVE_EXTRACT INPUT ${GOLDEN}/${CASE}.tar.xz DESTINATION ${E})
  execute_process(COMMAND ${DIFF} ${E}/${CASE}.toml ${W}/${CASE}.toml RESULT_VARIABLE rc OUTPUT_VARIABLE out)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "golden ${CASE}: the synthetic library changed (the generator, not the analysis):\n"
                        "${out}${hint}")
  endif()
else()
  file(COPY_FILE ${GOLDEN}/${CASE}.json ${E}/${CASE}.json)
endif()
execute_process(COMMAND ${DIFF} ${E}/${CASE}.json ${W}/${CASE}.json RESULT_VARIABLE rc OUTPUT_VARIABLE out
                ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "golden ${CASE}: ${CASE}.json differs from the golden result\n${out}${err}${hint}")
endif()
message(STATUS "golden ${CASE}: byte-identical")
