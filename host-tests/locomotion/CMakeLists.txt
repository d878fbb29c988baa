hakobu_portable_test(test_locomotion
  SOURCES test_walk_calibration.cpp test_waypoint_executor.cpp test_odometry.cpp
  DEPS hakobu_control)
