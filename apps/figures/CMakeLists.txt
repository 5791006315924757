# The paper's figures (Figs. 1-7) regenerated from computed data: the helicopter's modes, their
# reach tubes, the consistent graph and the nonlinear simulation, drawn with switchyard::render.
# An application library (`write_paper_figures`), used by `switchyard paper`, plus a small tool
# `switchyard_figures_tool OUT_DIR` that writes the figures alone. Built, not installed.
if(NOT TARGET switchyard_helicopter OR NOT TARGET switchyard_render)
  message(STATUS "apps/figures: skipped (needs switchyard_helicopter and switchyard_render)")
  return()
endif()
file(GLOB FIG_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
add_library(switchyard_figures STATIC ${FIG_SOURCES})
add_library(switchyard::figures ALIAS switchyard_figures)
# Position-independent: the Python module (python/) links it for switchyard.paper().
set_target_properties(switchyard_figures PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(switchyard_figures PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_compile_features(switchyard_figures PUBLIC cxx_std_20)
target_link_libraries(switchyard_figures PUBLIC switchyard_helicopter switchyard::render
  PRIVATE switchyard_flags fmt::fmt TBB::tbb)
foreach(dep sets reach graph)
  if(TARGET switchyard_${dep})
    target_link_libraries(switchyard_figures PUBLIC switchyard::${dep})
  endif()
endforeach()

add_executable(switchyard_figures_tool tool/main.cpp)
target_link_libraries(switchyard_figures_tool PRIVATE switchyard_figures switchyard_flags)

# Every public header compiles on its own.
switchyard_header_check(switchyard_figures)
