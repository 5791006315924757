# The second worked example (docs/modelling.md): a car on a two-lane road, its modes from the
# nonlinear plant through model::nonlinear_regulator_mode, and the Monte Carlo of a plan on the
# nonlinear plant. An application library: built, not installed.
file(GLOB CAR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(switchyard_car STATIC ${CAR_SOURCES})
target_include_directories(switchyard_car PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(switchyard_car PUBLIC cxx_std_20)
target_link_libraries(switchyard_car PUBLIC switchyard::model switchyard::graph
  PRIVATE switchyard_flags TBB::tbb fmt::fmt)
target_compile_definitions(switchyard_car PRIVATE SWITCHYARD_CAR_SOURCE_DIR="${CMAKE_CURRENT_SOURCE_DIR}")

# `switchyard_car_tool write-library [PATH] | modes | monte-carlo ...`
add_executable(switchyard_car_tool tool/main.cpp)
target_link_libraries(switchyard_car_tool PRIVATE switchyard_car switchyard_flags fmt::fmt)
if(TARGET switchyard_render)
  target_link_libraries(switchyard_car_tool PRIVATE switchyard::render)
  target_compile_definitions(switchyard_car_tool PRIVATE SWITCHYARD_HAVE_RENDER)
endif()

switchyard_header_check(switchyard_car)
