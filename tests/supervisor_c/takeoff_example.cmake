# Builds examples/supervisor-c/takeoff.c against the exported helicopter guards and dynamics
# and runs the takeoff plan from the paper's initial state with both switching rules.
# Arguments: SY, CC, LIB, OUT, EXAMPLE.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
  set(last_output "${out}" PARENT_SCOPE)
endfunction()

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
run(${SY} plan ${LIB} --from hover --to ascend --json ${OUT}/plan.json)
run(${SY} export ${LIB} --plan ${OUT}/plan.json --lang c --dynamics --vectors 10 -o ${OUT})
run(${CC} -std=c99 -Wall -Wextra -Werror -pedantic -ffp-contract=off -O2 -I ${OUT} ${EXAMPLE}/takeoff.c ${OUT}/sy_guards.c
    ${OUT}/sy_guards_dynamics.c -o ${OUT}/takeoff -lm)
foreach(rule first-entry after-entry-time)
  run(${OUT}/takeoff ${rule} -2 -0.2 1 0.5 0 0 48.02 0)
  foreach(expect "switch to cruise" "switch to ascend" "reached ascend")
    string(FIND "${last_output}" "${expect}" at)
    if(at EQUAL -1)
      message(FATAL_ERROR "takeoff ${rule}: expected '${expect}' in\n${last_output}")
    endif()
  endforeach()
endforeach()
