# hal/config: parsers for the OPEN-R configuration files (CONNECT.CFG,
# OBJECT.CFG, stub.cfg).  Robot-side and portable; used by the host runtime,
# the Memory Stick checker and the fuzzers.
hakobu_robot_library(hakobu_config GLOB ${CMAKE_CURRENT_SOURCE_DIR})
