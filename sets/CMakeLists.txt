file(GLOB SETS_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(sets SOURCES ${SETS_SOURCES}
  PUBLIC_DEPS Eigen3::Eigen Boost::headers
  PRIVATE_DEPS PkgConfig::CLP fmt::fmt)
# Boost.Interval's rounded arithmetic is only sound when the compiler may not assume the
# default rounding mode: every translation unit that includes the sets headers needs this.
get_target_property(sets_type switchyard_sets TYPE)
if(sets_type STREQUAL "INTERFACE_LIBRARY")
  target_compile_options(switchyard_sets INTERFACE -frounding-math)
else()
  target_compile_options(switchyard_sets PUBLIC -frounding-math)
endif()
