file(GLOB GRAPH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(graph SOURCES ${GRAPH_SOURCES}
  PUBLIC_DEPS switchyard::reach
  PRIVATE_DEPS TBB::tbb fmt::fmt tomlplusplus::tomlplusplus nlohmann_json::nlohmann_json)
