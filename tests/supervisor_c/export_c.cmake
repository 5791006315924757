# switchyard export --lang c, then the system C compiler builds the exported guards with the
# comparer (compare.c) and runs it on the export's 10^5 test vectors: the C code must answer
# every query as the C++ supervisor did. Arguments: SY, CC, LIB, OUT, SRC and either PLAN_FROM
# and PLAN_TO (a plan is made first with `switchyard plan --json`) or GRAPH=ON (with SYNTH=N:
# the library is a synthetic one of N modes, written to LIB first).
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGN}\n${out}\n${err}")
  endif()
  message(STATUS "${out}")
endfunction()

file(REMOVE_RECURSE ${OUT})
file(MAKE_DIRECTORY ${OUT})
if(SYNTH)
  # LIB is written here: `switchyard synth --modes SYNTH --seed 1`.
  run(${SY} synth --modes ${SYNTH} --seed 1 --no-density -o ${LIB})
endif()
if(GRAPH)
  run(${SY} export ${LIB} --graph --lang c -o ${OUT})
else()
  run(${SY} plan ${LIB} --from ${PLAN_FROM} --to ${PLAN_TO} --json ${OUT}/plan.json)
  run(${SY} export ${LIB} --plan ${OUT}/plan.json --lang c -o ${OUT})
endif()
foreach(f sy_guards.h sy_guards.c sy_guards.vectors sy_guards.guards)
  if(NOT EXISTS ${OUT}/${f})
    message(FATAL_ERROR "export did not write ${f}")
  endif()
endforeach()
run(${CC} -std=c99 -Wall -Wextra -Werror -pedantic -ffp-contract=off -O2 -I ${OUT} ${SRC}/compare.c ${OUT}/sy_guards.c
    -o ${OUT}/compare -lm)
run(${OUT}/compare ${OUT}/sy_guards.vectors)
