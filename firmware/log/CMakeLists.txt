# firmware/log: the self-describing log format (writer, robust reader,
# CRC-32, the record-type table generated from firmware/msg/messages.def).
# Robot-side and portable.
hakobu_robot_library(hakobu_log GLOB ${CMAKE_CURRENT_SOURCE_DIR} DEPS hakobu_msg)
