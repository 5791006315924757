# The `switchyard` command line (docs/graph.md lists the subcommands and exit codes).
file(GLOB SWITCHYARD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(switchyard ${SWITCHYARD_CLI_SOURCES})
target_compile_definitions(switchyard PRIVATE SWITCHYARD_VERSION="${PROJECT_VERSION}")
target_link_libraries(switchyard PRIVATE switchyard::graph CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt TBB::tbb
  switchyard_flags ${SWITCHYARD_ALLOCATOR})
# `switchyard paper` needs the helicopter example library; the CLI builds without it.
if(TARGET switchyard_helicopter)
  target_link_libraries(switchyard PRIVATE switchyard_helicopter)
  target_compile_definitions(switchyard PRIVATE SWITCHYARD_HAVE_HELICOPTER=1)
endif()
# `switchyard plot` draws with the render module; the CLI builds without it.
if(TARGET switchyard_render)
  target_link_libraries(switchyard PRIVATE switchyard::render)
  target_compile_definitions(switchyard PRIVATE SWITCHYARD_HAVE_RENDER=1)
endif()
if(TARGET switchyard_figures)
  target_link_libraries(switchyard PRIVATE switchyard_figures)
  target_compile_definitions(switchyard PRIVATE SWITCHYARD_HAVE_FIGURES=1)
endif()
install(TARGETS switchyard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
