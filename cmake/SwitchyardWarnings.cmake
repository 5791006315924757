# switchyard_module(NAME SOURCES... [DEPS ...]) is in cmake/SwitchyardModule.cmake; this file only
# sets the warning and sanitizer flags that every target of the project shares.
add_library(switchyard_flags INTERFACE)
target_compile_options(switchyard_flags INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wconversion
  -Wno-sign-conversion -Wnon-virtual-dtor -Wold-style-cast -Wcast-align -Woverloaded-virtual)
if(SWITCHYARD_WERROR)
  target_compile_options(switchyard_flags INTERFACE -Werror)
endif()
if(SWITCHYARD_SANITIZE)
  target_compile_options(switchyard_flags INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer
    -fno-sanitize-recover=undefined)
  target_link_options(switchyard_flags INTERFACE -fsanitize=address,undefined)
  # -O1 -g1 (after the build type's flags, so they win): the sanitizer build compiles about
  # as fast as it runs its tests, and reports keep their file:line.
  target_compile_options(switchyard_flags INTERFACE -O1 -g1)
  # GCC 12's flow-based warnings misfire on instrumented code inside libstdc++ (<regex>,
  # std::string::assign: "may be used uninitialized", "accessing 9223372036854775810 bytes"),
  # GCC bugs 105562 / 105329. They stay warnings here; the normal build keeps them errors.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU")
    target_compile_options(switchyard_flags INTERFACE -Wno-error=maybe-uninitialized -Wno-error=restrict
      -Wno-error=stringop-overflow -Wno-error=stringop-overread -Wno-error=array-bounds)
  endif()
endif()

add_custom_target(switchyard_header_checks)

# switchyard_header_check(target): every public header under ./include compiles on its own
# (one generated translation unit per header, built by the target switchyard_header_checks).
function(switchyard_header_check target)
  file(GLOB_RECURSE hdrs RELATIVE ${CMAKE_CURRENT_SOURCE_DIR}/include CONFIGURE_DEPENDS
    ${CMAKE_CURRENT_SOURCE_DIR}/include/*.hpp)
  set(srcs)
  foreach(h IN LISTS hdrs)
    string(MAKE_C_IDENTIFIER ${h} id)
    set(src ${CMAKE_CURRENT_BINARY_DIR}/header_check/${id}.cpp)
    file(CONFIGURE OUTPUT ${src} CONTENT "#include <${h}>\n#include <${h}>\n")
    list(APPEND srcs ${src})
  endforeach()
  if(srcs)
    add_library(${target}_header_check OBJECT EXCLUDE_FROM_ALL ${srcs})
    target_link_libraries(${target}_header_check PRIVATE ${target} switchyard_flags)
    add_dependencies(switchyard_header_checks ${target}_header_check)
  endif()
endfunction()

# switchyard_module(name SOURCES a.cpp b.cpp PUBLIC_DEPS x y PRIVATE_DEPS z)
# Creates the library target switchyard_<name>, alias switchyard::<name>, with public headers
# under <name>/include, installed and exported as switchyard::<name>.
function(switchyard_module name)
  cmake_parse_arguments(M "" "" "SOURCES;PUBLIC_DEPS;PRIVATE_DEPS" ${ARGN})
  if(M_SOURCES)
    add_library(switchyard_${name} ${M_SOURCES})
    set(scope PUBLIC)
    set_target_properties(switchyard_${name} PROPERTIES OUTPUT_NAME switchyard_${name}
      POSITION_INDEPENDENT_CODE ON)
    target_link_libraries(switchyard_${name} PRIVATE $<BUILD_INTERFACE:switchyard_flags> ${M_PRIVATE_DEPS})
  else()
    # A module with headers only (or not yet any sources) is an interface library.
    add_library(switchyard_${name} INTERFACE)
    set(scope INTERFACE)
  endif()
  add_library(switchyard::${name} ALIAS switchyard_${name})
  set_target_properties(switchyard_${name} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(switchyard_${name} ${scope}
    $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
    $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
  target_compile_features(switchyard_${name} ${scope} cxx_std_20)
  target_link_libraries(switchyard_${name} ${scope} ${M_PUBLIC_DEPS})
  install(TARGETS switchyard_${name} EXPORT switchyardTargets
    ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR} LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
  install(DIRECTORY include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
  switchyard_header_check(switchyard_${name})
endfunction()
