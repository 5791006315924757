file(GLOB GRAPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
find_package(SQLite3 REQUIRED)  # the result store (Debian: libsqlite3-dev)
switchyard_module(graph SOURCES ${GRAPH_SOURCES}
  PUBLIC_DEPS switchyard::reach switchyard::model switchyard::supervisor
  PRIVATE_DEPS TBB::tbb fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json SQLite::SQLite3)

# The fingerprint of the analysis code that the store keys its results by (stored_build.hpp):
# the sources of sets and reach and of the store's encodings, the compiler and the build type. A change to any of them
# re-runs the configuration (CONFIGURE_DEPENDS) and makes earlier stored results unreachable.
file(GLOB_RECURSE SWITCHYARD_ANALYSIS_FILES CONFIGURE_DEPENDS
  ${PROJECT_SOURCE_DIR}/sets/src/* ${PROJECT_SOURCE_DIR}/sets/include/*
  ${PROJECT_SOURCE_DIR}/reach/src/* ${PROJECT_SOURCE_DIR}/reach/include/*
  ${PROJECT_SOURCE_DIR}/graph/src/store_codec.cpp ${PROJECT_SOURCE_DIR}/graph/src/store_names.cpp
  ${PROJECT_SOURCE_DIR}/graph/src/stored_build.cpp)
list(SORT SWITCHYARD_ANALYSIS_FILES)
set(analysis_digests "${CMAKE_CXX_COMPILER_ID} ${CMAKE_CXX_COMPILER_VERSION} ${CMAKE_BUILD_TYPE} ${CMAKE_CXX_FLAGS}")
foreach(f IN LISTS SWITCHYARD_ANALYSIS_FILES)
  file(SHA256 ${f} d)
  string(APPEND analysis_digests " ${d}")
endforeach()
string(SHA256 SWITCHYARD_ANALYSIS_CODE "${analysis_digests}")
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${SWITCHYARD_ANALYSIS_FILES})
set_source_files_properties(${CMAKE_CURRENT_SOURCE_DIR}/src/stored_build.cpp PROPERTIES
  COMPILE_DEFINITIONS "SWITCHYARD_ANALYSIS_CODE=\"${SWITCHYARD_ANALYSIS_CODE}\"")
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
