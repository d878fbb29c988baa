# vision/: colour tables, segmentation, line extraction (integer arithmetic),
# camera model, and the Target box model.  Robot-side code.
hakobu_robot_library(hakobu_vision GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                     DEPS hakobu_msg hakobu_control Eigen3::Eigen)
