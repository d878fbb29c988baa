# What the robot's objects read from the Memory Stick when they start
# (OPEN-R/MW/DATA): the colour table, the target spec, the landmark map,
# and the parts the cognition object runs with (the Pilot, the camera
# projector).  Robot-side; hal/openr's DoInit calls it, host tests too.
hakobu_robot_library(hakobu_setup GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                     DEPS hakobu_vision_object hakobu_cognition_object hakobu_locomotion_object hakobu_control hakobu_vision hakobu_msg
                          hakobu_hal)
