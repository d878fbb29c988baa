# The telnet debug console: command language (portable, robot-side) and the
# Console object.  Transports: hal/host/tcp_console (host), hal/openr (robot).
hakobu_robot_library(hakobu_console GLOB ${CMAKE_CURRENT_SOURCE_DIR} DEPS hakobu_msg hakobu_hal hakobu_log)
