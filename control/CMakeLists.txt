# control/: coordinate frames, kinematics, waypoints and their executor, the
# walk engine, the Pilot.  Robot-side code.
hakobu_robot_library(hakobu_control GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                     DEPS hakobu_msg Eigen3::Eigen)
