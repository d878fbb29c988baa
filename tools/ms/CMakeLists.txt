# hakobu_ms: the Memory Stick tooling behind `hakobu ms` (check, flash,
# image, wlan).  Host only; images are handled with mtools.
hakobu_host_library(hakobu_ms GLOB ${CMAKE_CURRENT_SOURCE_DIR} DEPS hakobu_config hakobu_setup)
