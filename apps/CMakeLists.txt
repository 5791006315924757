# The switchyard command line, the helicopter example and the bench program. Each
# subfolder adds its own targets when it has sources.
foreach(sub helicopter car figures switchyard bench)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${sub}/CMakeLists.txt)
    add_subdirectory(${sub})
  endif()
endforeach()
