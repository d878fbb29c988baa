# tools/: the `hakobu` host command and the simulator.  Host only.
hakobu_add_children(${CMAKE_CURRENT_SOURCE_DIR})
