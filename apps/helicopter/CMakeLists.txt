# The paper's helicopter (Examples 1 and 2): plant, mode controllers, sound linearisation
# remainders, the four SetpointModes, the takeoff plan, simulation and Monte Carlo validation,
# and run_paper() behind `switchyard paper`. An application library: built, not installed.
file(GLOB HELI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(switchyard_helicopter STATIC ${HELI_SOURCES})
add_library(switchyard::helicopter ALIAS switchyard_helicopter)
# Position-independent: the Python module (python/) links it for switchyard.paper().
set_target_properties(switchyard_helicopter PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(switchyard_helicopter PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(switchyard_helicopter PUBLIC cxx_std_20)
target_link_libraries(switchyard_helicopter PUBLIC switchyard::sets Boost::headers
  PRIVATE switchyard_flags TBB::tbb fmt::fmt nlohmann_json::nlohmann_json)
foreach(dep reach model graph)
  if(TARGET switchyard_${dep})
    target_link_libraries(switchyard_helicopter PUBLIC switchyard::${dep})
  endif()
endforeach()
# Where helicopter.toml lives in the source tree (the regeneration tool writes it there).
target_compile_definitions(switchyard_helicopter PRIVATE
  SWITCHYARD_HELICOPTER_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# `switchyard_helicopter_tool write-library|paper|...`: regenerates apps/helicopter/helicopter.toml
# and runs the paper without the graph engineer's CLI.
add_executable(switchyard_helicopter_tool tool/main.cpp)
target_link_libraries(switchyard_helicopter_tool PRIVATE switchyard_helicopter switchyard_flags fmt::fmt)

# Every public header compiles on its own.
switchyard_header_check(switchyard_helicopter)
