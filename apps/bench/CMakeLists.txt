# switchyard_bench: Google Benchmark cases (one file per module: bench_sets.cpp, later
# bench_reach.cpp, ...), the machine's peak floating-point rate (bench_peak.cpp) and the named
# cases of /work/shared/BENCHMARKS.md (bench_zonotope_loop.cpp). New files are globbed.
if(NOT SWITCHYARD_BUILD_BENCH)
  return()
endif()
find_package(benchmark REQUIRED)
file(GLOB BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(switchyard_bench ${BENCH_SOURCES})
target_link_libraries(switchyard_bench PRIVATE benchmark::benchmark switchyard::sets switchyard_flags ${SWITCHYARD_ALLOCATOR})
# Cases of the other modules (bench_reach.cpp, ...) compile when their library is linked.
foreach(mod reach graph)
  if(TARGET switchyard::${mod})
    target_link_libraries(switchyard_bench PRIVATE switchyard::${mod})
  endif()
endforeach()
# bench_supervisor.cpp reads the helicopter library from the source tree.
target_compile_definitions(switchyard_bench PRIVATE SWITCHYARD_BENCH_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
