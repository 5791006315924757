# The `switchyard` command line (docs/graph.md lists the subcommands and exit codes).
file(GLOB SWITCHYARD_CLI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(switchyard ${SWITCHYARD_CLI_SOURCES})
target_compile_definitions(switchyard PRIVATE SWITCHYARD_VERSION="${PROJECT_VERSION}")
target_link_libraries(switchyard PRIVATE switchyard::graph CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt TBB::tbb
  switchyard_flags ${SWITCHYARD_ALLOCATOR})
if(SWITCHYARD_ALLOCATOR STREQUAL "mimalloc")
  target_compile_definitions(switchyard PRIVATE SWITCHYARD_HAVE_MIMALLOC=1)
endif()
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
# Graph construction over MPI (docs/graph.md): built when CMake finds MPI (Debian: libopenmpi-dev),
# used only when the command runs under mpirun; without MPI nothing changes.
set(MPI_CXX_SKIP_MPICXX ON)  # the C API only, not the removed C++ bindings
find_package(MPI COMPONENTS CXX QUIET)
if(MPI_CXX_FOUND)
  file(GLOB SWITCHYARD_MPI_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mpi/*.cpp)
  target_sources(switchyard PRIVATE ${SWITCHYARD_MPI_SOURCES})
  target_link_libraries(switchyard PRIVATE MPI::MPI_CXX)
  target_compile_definitions(switchyard PRIVATE SWITCHYARD_HAVE_MPI=1)
  message(STATUS "switchyard: MPI found (${MPI_CXX_LIBRARIES}): graph and sweep run under mpirun")
endif()
install(TARGETS switchyard RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
