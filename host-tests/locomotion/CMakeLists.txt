hakobu_portable_test(test_locomotion
  SOURCES test_walk_calibration.cpp test_waypoint_executor.cpp test_odometry.cpp test_walk_engine.cpp
          test_head_motion.cpp test_locomotion_object.cpp test_no_heap.cpp
  DEPS hakobu_locomotion_object hakobu_control hakobu_config)
