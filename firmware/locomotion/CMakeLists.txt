# The Locomotion object: glue between its ports and control/ (waypoint
# executor, walk engine, head motion, dead reckoning).  Robot-side.
hakobu_robot_library(hakobu_locomotion_object GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                     DEPS hakobu_control hakobu_msg hakobu_hal)
