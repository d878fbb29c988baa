# tools/: the `hakobu` host command and the simulator.  Host only.
# cli/ comes last: its CMakeLists links whichever tools libraries exist
# (if(TARGET ...)), so they must be defined before it.
file(GLOB tool_children RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*/CMakeLists.txt)
list(SORT tool_children)
foreach(child ${tool_children})
  get_filename_component(sub ${child} DIRECTORY)
  if(NOT sub STREQUAL "cli")
    add_subdirectory(${sub})
  endif()
endforeach()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/cli/CMakeLists.txt)
  add_subdirectory(cli)
endif()
