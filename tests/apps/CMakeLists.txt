# End-to-end tests of the command line: each runs the `switchyard` binary through
# run_case.cmake, which checks the exit code, the messages and the files written.
if(NOT TARGET switchyard)
  return()
endif()
set(SY $<TARGET_FILE:switchyard>)
set(EX ${PROJECT_SOURCE_DIR}/examples/three-modes.toml)
set(OUT ${CMAKE_CURRENT_BINARY_DIR}/out)
file(MAKE_DIRECTORY ${OUT})

function(cli_test name)
  add_test(NAME cli_${name} COMMAND ${CMAKE_COMMAND} ${ARGN} -P ${CMAKE_CURRENT_SOURCE_DIR}/run_case.cmake)
  set_tests_properties(cli_${name} PROPERTIES LABELS "unit;cli")
endfunction()

# --- the bad-input corpus: each file names its expected message in its first line -------------
file(GLOB bad_inputs CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bad/*.toml)
foreach(f IN LISTS bad_inputs)
  get_filename_component(stem ${f} NAME_WE)
  cli_test(bad_${stem} "-DARGS=${SY}\;graph\;${f}\;--json\;${OUT}/bad_${stem}.json" -DCODE=3 -DEXPECT_FROM=${f}
    -DNOFILE=${OUT}/bad_${stem}.json)
endforeach()
cli_test(bad_missing_file "-DARGS=${SY}\;check\;${OUT}/does-not-exist.toml" -DCODE=3
  "-DSTDERR=does-not-exist.toml:0:0: file: expected a readable mode library file")

# --- the example library --------------------------------------------------------------------
cli_test(help "-DARGS=${SY}\;--help" -DCODE=0 -DSTDOUT=Exit\ codes)
cli_test(plan_help "-DARGS=${SY}\;plan\;--help" -DCODE=0 -DSTDOUT=--from-ref)
cli_test(usage_error "-DARGS=${SY}\;plan\;${EX}" -DCODE=2)
cli_test(check_example "-DARGS=${SY}\;check\;${EX}" -DCODE=0 "-DSTDOUT=3 modes")
cli_test(check_plant_example "-DARGS=${SY}\;check\;${PROJECT_SOURCE_DIR}/examples/three-modes-plant.toml" -DCODE=0
  "-DSTDOUT=error dynamics A = (A - BK)_TT = [[0, 1], [-1, -2]]")
cli_test(graph_example "-DARGS=${SY}\;graph\;${EX}\;--json\;${OUT}/graph.json\;--dot\;${OUT}/graph.dot" -DCODE=0
  -DJSON=${OUT}/graph.json
  "-DJSON_CHECKS=modes.length=3\;transitions.length=5\;rejected.length=4\;submodes.length=10\;transitions.0.from=hold\;transitions.0.to=cruise\;summary.links=10")
cli_test(plan_takeoff "-DARGS=${SY}\;plan\;${EX}\;--from\;hold\;--to\;fast\;--from-ref=0\;--json\;${OUT}/plan.json" -DCODE=0
  -DJSON=${OUT}/plan.json
  "-DJSON_CHECKS=found=ON\;sequence.length=3\;sequence.0=hold\;sequence.1=cruise\;sequence.2=fast\;submodes.1=cruise^hold-cruise\;references.0.r.0=0.0")
cli_test(plan_time "-DARGS=${SY}\;plan\;${EX}\;--from\;cruise\;--to\;fast\;--cost\;time\;--json\;-" -DCODE=0 "-DSTDOUT=\"cost\": \"time\"")
cli_test(plan_unreachable "-DARGS=${SY}\;plan\;${EX}\;--from\;cruise\;--to\;hold\;--json\;${OUT}/noplan.json" -DCODE=4
  "-DSTDOUT=blocked by (cruise, hold)" -DJSON=${OUT}/noplan.json "-DJSON_CHECKS=found=OFF\;status=no-path")
cli_test(plan_bad_reference "-DARGS=${SY}\;plan\;${EX}\;--from\;cruise\;--to\;fast\;--from-ref=5" -DCODE=5
  "-DSTDOUT=outside R_cruise")
cli_test(plan_unknown_mode "-DARGS=${SY}\;plan\;${EX}\;--from\;hover\;--to\;fast" -DCODE=2 "-DSTDERR=no mode named 'hover'")
cli_test(plan_wrong_dimension "-DARGS=${SY}\;plan\;${EX}\;--from\;cruise\;--to\;fast\;--from-ref=1,2" -DCODE=2
  "-DSTDERR=reference components")
cli_test(simulate_takeoff "-DARGS=${SY}\;simulate\;${EX}\;--from\;hold\;--to\;fast\;--from-ref=3\;--samples\;100\;--csv\;${OUT}/run.csv"
  -DCODE=0 "-DSTDOUT=100 of 100 random initial states completed the plan")
cli_test(simulate_x0_outside "-DARGS=${SY}\;simulate\;${EX}\;--from\;cruise\;--to\;fast\;--x0=0,5" -DCODE=5 "-DSTDERR=is not in S_cruise")
cli_test(sweep "-DARGS=${SY}\;sweep\;${EX}\;--from\;cruise\;--to\;fast\;--grid\;7\;--csv\;${OUT}/sweep.csv" -DCODE=0
  "-DSTDOUT=49 reference pairs")
cli_test(synth "-DARGS=${SY}\;synth\;--modes\;4\;--seed\;3\;-o\;${OUT}/synth4.toml" -DCODE=0 "-DSTDOUT=edge density")
cli_test(synth_graph "-DARGS=${SY}\;graph\;${OUT}/synth4.toml" -DCODE=0 "-DSTDOUT=4 modes")
set_tests_properties(cli_synth PROPERTIES FIXTURES_SETUP synth4)
set_tests_properties(cli_synth_graph PROPERTIES FIXTURES_REQUIRED synth4)

# The helicopter library written by the helicopter app (apps/helicopter/helicopter.toml).
if(EXISTS ${PROJECT_SOURCE_DIR}/apps/helicopter/helicopter.toml)
  cli_test(graph_helicopter "-DARGS=${SY}\;graph\;${PROJECT_SOURCE_DIR}/apps/helicopter/helicopter.toml\;--json\;${OUT}/heli.json"
    -DCODE=0 -DJSON=${OUT}/heli.json "-DJSON_CHECKS=modes.length=4")
endif()
# The synthetic library's edge density needs a full graph build of its 4 modes (well under a
# second since reach's quick rejections; it took minutes before and ran with the long suite).
set_tests_properties(cli_synth cli_synth_graph PROPERTIES LABELS "cli")

# --- export (docs/supervisor.md) ------------------------------------------------------------
cli_test(export_needs_plan_or_graph "-DARGS=${SY}\;export\;${EX}\;--lang\;c\;-o\;${OUT}/export-none" -DCODE=2
  "-DSTDERR=give exactly one of --plan PLAN.json and --graph")
cli_test(export_bad_plan "-DARGS=${SY}\;export\;${EX}\;--plan\;${EX}\;-o\;${OUT}/export-bad" -DCODE=2 "-DSTDERR=not JSON")
cli_test(export_graph_guards "-DARGS=${SY}\;export\;${EX}\;--graph\;--lang\;guards\;-o\;${OUT}/export-guards" -DCODE=0
  "-DSTDOUT=3 modes, 5 transitions")

# --- a hostile user: generated bad flags and paths, signals mid-write, write errors ------------
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_hostile COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_cli.py ${SY} ${EX} ${OUT}/hostile --quick)
  set_tests_properties(cli_hostile PROPERTIES LABELS "unit;cli" TIMEOUT 900)
  add_test(NAME cli_hostile_long COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/hostile_cli.py ${SY} ${EX} ${OUT}/hostile-long)
  set_tests_properties(cli_hostile_long PROPERTIES LABELS "long;cli" TIMEOUT 1800)
endif()
