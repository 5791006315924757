file(GLOB REACH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(reach SOURCES ${REACH_SOURCES}
  PUBLIC_DEPS switchyard::sets
  PRIVATE_DEPS TBB::tbb fmt::fmt)
