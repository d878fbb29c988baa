# The `hakobu` host command: every tools/cli/*.cpp is part of it (commands
# register themselves, see command.h).  It links every hakobu library that
# exists; add a new library's name here once.
file(GLOB cli_sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cpp)
add_executable(hakobu ${cli_sources})
target_compile_options(hakobu PRIVATE ${HAKOBU_WARNINGS})
target_compile_definitions(hakobu PRIVATE HAKOBU_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
                                          HAKOBU_SHARED_DATA="${HAKOBU_SHARED_DATA}")
set(hakobu_cli_libs hakobu_msg hakobu_hal)
foreach(lib hakobu_sim_demo hakobu_sim hakobu_replay hakobu_host hakobu_console hakobu_ms
            hakobu_vision_object hakobu_cognition_object hakobu_locomotion_object
            hakobu_pilot_eval hakobu_vision hakobu_control hakobu_config hakobu_log
            hakobu_imageio)
  if(TARGET ${lib})
    list(APPEND hakobu_cli_libs ${lib})
  endif()
endforeach()
target_link_libraries(hakobu PRIVATE ${hakobu_cli_libs})
set_target_properties(hakobu PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
