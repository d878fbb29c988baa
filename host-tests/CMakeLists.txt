# host-tests/: one GoogleTest binary per area (host-tests/<area>/).
hakobu_add_children(${CMAKE_CURRENT_SOURCE_DIR})
