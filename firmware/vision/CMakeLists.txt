# The Vision object: glue between its ports and vision/ (colour table,
# segmentation, line extraction).  Robot-side.
hakobu_robot_library(hakobu_vision_object GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                     DEPS hakobu_vision hakobu_msg hakobu_hal)
