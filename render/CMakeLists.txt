file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(render SOURCES ${RENDER_SOURCES}
  PUBLIC_DEPS switchyard::sets
  PRIVATE_DEPS PkgConfig::CAIRO PkgConfig::OSMESA PkgConfig::GVC fmt::fmt)

# A demo that writes one example of each kind of drawing (not installed, not built by default).
if(TARGET switchyard_render)
  add_executable(render_demo EXCLUDE_FROM_ALL ${CMAKE_CURRENT_SOURCE_DIR}/demo/render_demo.cpp)
  target_link_libraries(render_demo PRIVATE switchyard::render switchyard_flags fmt::fmt)
endif()
