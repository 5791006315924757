# switchyard::model: from a plant and its controller to a SetpointMode (docs/modelling.md).
# Depends on sets and reach only; graph's loader uses it for [mode.plant].
file(GLOB MODEL_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/src/*.cpp)
switchyard_module(model SOURCES ${MODEL_SOURCES}
  PUBLIC_DEPS switchyard::reach
  PRIVATE_DEPS fmt::fmt)
