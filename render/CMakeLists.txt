file(GLOB RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(render SOURCES ${RENDER_SOURCES}
  PUBLIC_DEPS switchyard::sets
  PRIVATE_DEPS PkgConfig::CAIRO PkgConfig::OSMESA PkgConfig::GVC fmt::fmt)
