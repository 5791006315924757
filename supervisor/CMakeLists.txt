# The on-line supervisor (docs/supervisor.md): the C++ standard library only (no Eigen, fmt or
# JSON), so that it builds for an embedded target. -ffp-contract=off: a fused multiply-add would
# change the rounded values the guards' error bounds are written for, and the exported C code
# (switchyard export --lang c) must decide bit for bit as this library does.
file(GLOB SUPERVISOR_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(supervisor SOURCES ${SUPERVISOR_SOURCES})
target_compile_options(switchyard_supervisor PRIVATE -ffp-contract=off)
