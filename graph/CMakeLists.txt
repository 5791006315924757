file(GLOB GRAPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(graph SOURCES ${GRAPH_SOURCES}
  PUBLIC_DEPS switchyard::reach switchyard::model switchyard::supervisor
  PRIVATE_DEPS TBB::tbb fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)

# libFuzzer target for the loader (needs clang++): configure a separate build folder with
#   cmake -S . -B build-fuzz -DCMAKE_CXX_COMPILER=clang++ -DSWITCHYARD_FUZZ=ON -DSWITCHYARD_BUILD_RENDER=OFF
# and see docs/graph.md ("Fuzzing the loader").
option(SWITCHYARD_FUZZ "Build the libFuzzer target switchyard_fuzz_load_library (clang++ only)" OFF)
if(SWITCHYARD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
    message(FATAL_ERROR "SWITCHYARD_FUZZ needs clang++ (-DCMAKE_CXX_COMPILER=clang++)")
  endif()
  add_executable(switchyard_fuzz_load_library fuzz/fuzz_load_library.cpp)
  target_link_libraries(switchyard_fuzz_load_library PRIVATE switchyard::graph)
  target_compile_options(switchyard_fuzz_load_library PRIVATE -fsanitize=fuzzer,address,undefined)
  target_link_options(switchyard_fuzz_load_library PRIVATE -fsanitize=fuzzer,address,undefined)
endif()
