# firmware/: the message headers and the three objects (vision, cognition,
# locomotion) plus the console; each object's directory adds itself.
hakobu_robot_library(hakobu_msg DEPS hakobu_hal)
hakobu_add_children(${CMAKE_CURRENT_SOURCE_DIR})
