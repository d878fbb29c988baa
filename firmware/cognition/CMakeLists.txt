# The Cognition object: glue between its ports and the Target model
# (vision/target_*) and the Pilot (control/pilot*).
hakobu_robot_library(hakobu_cognition_object GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                     DEPS hakobu_vision hakobu_msg hakobu_hal)
