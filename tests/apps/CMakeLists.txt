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
cli_test(check_assumption1 "-DARGS=${SY}\;check\;${EX}" -DCODE=0
  "-DSTDOUT=assumption 1: cruise: proven for r in")
cli_test(check_assumption1_long_tube "-DARGS=${SY}\;check\;${CMAKE_CURRENT_SOURCE_DIR}/late-disturbance-piece.toml" -DCODE=0
  "-DSTDOUT=assumption 1: hold: unknown: the tube up to 90060 s that the proof needs cannot be computed")
# Issue 15's vehicle case: fwd's references reach v = 6, its constraint is v < 5.
set(VEHICLE ${CMAKE_CURRENT_SOURCE_DIR}/vehicle-fwd.toml)
cli_test(check_assumption1_vehicle "-DARGS=${SY}\;check\;${VEHICLE}" -DCODE=0
  "-DSTDOUT=assumption 1: fwd: proven-on-part for r in [0] .. [4.49")
cli_test(graph_assumption1_vehicle "-DARGS=${SY}\;graph\;${VEHICLE}\;--json\;${OUT}/vehicle.json" -DCODE=0
  -DJSON=${OUT}/vehicle.json
  "-DJSON_CHECKS=modes.1.name=fwd\;modes.1.assumption1.verdict=proven-on-part\;modes.0.assumption1.verdict=proven\;modes.1.assumption1.references.lower.0=0.0")
cli_test(plan_assumption1_vehicle "-DARGS=${SY}\;plan\;${VEHICLE}\;--from\;stop\;--to\;fwd\;--to-ref=6" -DCODE=5
  "-DSTDOUT=where Assumption 1 is proven for mode fwd")
cli_test(plan_assumption1_vehicle_inside "-DARGS=${SY}\;plan\;${VEHICLE}\;--from\;fwd\;--to\;fwd\;--from-ref=4" -DCODE=0
  "-DSTDOUT=r_fwd = [4]")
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

# --- the result store (graph --store, docs/graph.md): byte-identical JSON, incremental counts,
# kill -9 mid-build, corrupt and foreign files, concurrent runs --------------------------------
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_store_incremental COMMAND ${Python3_EXECUTABLE} ${PROJECT_SOURCE_DIR}/apps/bench/store_bench.py ${SY}
    ${OUT}/store-incremental --modes 12)
  set_tests_properties(cli_store_incremental PROPERTIES LABELS "unit;cli" TIMEOUT 300)
endif()
if(Python3_Interpreter_FOUND)
  add_test(NAME cli_store_failures COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/store_cli.py ${SY} ${OUT}/store-failures)
  set_tests_properties(cli_store_failures PROPERTIES LABELS "unit;cli" TIMEOUT 600)
endif()

# --- graph and sweep over MPI (docs/graph.md): 2 and 3 ranks against one process, a killed rank; with the store
set(MPI_CXX_SKIP_MPICXX ON)
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND AND MPIEXEC_EXECUTABLE AND Python3_Interpreter_FOUND)
  add_test(NAME cli_mpi_graph COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_cli.py ${MPIEXEC_EXECUTABLE} ${SY}
    ${OUT}/mpi)
  set_tests_properties(cli_mpi_graph PROPERTIES LABELS "unit;cli" TIMEOUT 600)
  add_test(NAME cli_mpi_store COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_store_cli.py ${MPIEXEC_EXECUTABLE} ${SY}
    ${OUT}/mpi-store)
  set_tests_properties(cli_mpi_store PROPERTIES LABELS "unit;cli" TIMEOUT 600)
  add_test(NAME cli_mpi_sweep COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/mpi_sweep_cli.py ${MPIEXEC_EXECUTABLE} ${SY}
    ${EX} ${OUT}/mpi-sweep)
  set_tests_properties(cli_mpi_sweep PROPERTIES LABELS "unit;cli" TIMEOUT 600)
endif()

# switchyard explain: the hold case (hold-tight.toml) names its limiting bound, margin and hint;
# one reference pair; a reference outside R; half a pair.
set(HOLD ${CMAKE_CURRENT_SOURCE_DIR}/hold-tight.toml)
cli_test(explain_hold "-DARGS=${SY}\;explain\;${HOLD}\;--from\;hold\;--to\;cruise\;--json\;${OUT}/explain-hold.json" -DCODE=0
  "-DSTDOUT=inequality:   v <= 4.05 (X_hold) (coordinate 1 = v)" -DJSON=${OUT}/explain-hold.json
  "-DJSON_CHECKS=verdict=unknown\;shape=empty\;explanation.set=X_from\;explanation.coordinate=1\;explanation.hint=finer-step\;explanation.time.0=0.0")
cli_test(explain_hold_finer "-DARGS=${SY}\;explain\;${HOLD}\;--from\;hold\;--to\;cruise\;--step\;0.02" -DCODE=0
  "-DSTDOUT=consistent, R^ij product")
cli_test(explain_point "-DARGS=${SY}\;explain\;${EX}\;--from\;cruise\;--to\;fast\;--from-ref=2\;--to-ref=3\;--json\;-" -DCODE=0
  "-DSTDOUT=\"set\": \"S_to\"")
cli_test(explain_bad_reference "-DARGS=${SY}\;explain\;${EX}\;--from\;cruise\;--to\;fast\;--from-ref=5\;--to-ref=3\;--json\;${OUT}/explain-bad.json"
  -DCODE=5 "-DSTDERR=outside R_cruise" -DNOFILE=${OUT}/explain-bad.json)
cli_test(explain_half_pair "-DARGS=${SY}\;explain\;${EX}\;--from\;cruise\;--to\;fast\;--from-ref=2" -DCODE=2 "-DSTDERR=give both")

# simulate: the default start is a stated point of S_from that is not the equilibrium; random
# and corner disturbances inside W; it says what it checked.
cli_test(simulate_default_start "-DARGS=${SY}\;simulate\;${EX}\;--from\;hold\;--to\;fast\;--from-ref=3" -DCODE=0
  "-DSTDOUT=x0 = [3, 3.6] (default: S_hold([3])'s blocks at 90 % of their extent along their last coordinate; the equilibrium is [3, 0])")
cli_test(simulate_random_w "-DARGS=${SY}\;simulate\;${EX}\;--from\;hold\;--to\;fast\;--from-ref=3\;--disturbance\;random\;--seed\;7\;--samples\;50"
  -DCODE=0 "-DSTDOUT=50 of 50 random initial states completed the plan")
cli_test(simulate_corners_w "-DARGS=${SY}\;simulate\;${EX}\;--from\;hold\;--to\;fast\;--from-ref=3\;--disturbance\;corners" -DCODE=0
  "-DSTDOUT=2 of 2 disturbance corners (sign patterns of W's generators) completed the plan from x0")
cli_test(simulate_says_checked "-DARGS=${SY}\;simulate\;${EX}\;--from\;hold\;--to\;fast\;--from-ref=3" -DCODE=0
  "-DSTDOUT=checked: every stage's X_i along the whole run (the last stage for 10 s after its entry)")
cli_test(simulate_bad_disturbance "-DARGS=${SY}\;simulate\;${EX}\;--from\;hold\;--to\;fast\;--disturbance\;gusty" -DCODE=2)

# --- docs/modelling.md's car walk-through: every command run, its shown output checked, every
# C++ block found in apps/car's sources (tests/apps/modelling_doc.py) ---------------------------
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND AND TARGET switchyard_car_tool)
  set(doc_args ${PROJECT_SOURCE_DIR}/docs/modelling.md ${PROJECT_SOURCE_DIR} ${SY} $<TARGET_FILE:switchyard_car_tool>)
  add_test(NAME cli_modelling_doc COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/modelling_doc.py ${doc_args}
    ${OUT}/modelling-doc --quick)
  set_tests_properties(cli_modelling_doc PROPERTIES LABELS "unit;cli")
  add_test(NAME cli_modelling_doc_long COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/modelling_doc.py ${doc_args}
    ${OUT}/modelling-doc-long)
  set_tests_properties(cli_modelling_doc_long PROPERTIES LABELS "long;cli" TIMEOUT 1800)
endif()
