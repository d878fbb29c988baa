# Geometry: Pose2D, frames, head and leg kinematics, the camera model.
hakobu_portable_test(test_geometry
  SOURCES test_pose2d.cpp test_frames.cpp test_head.cpp test_legs.cpp
  DEPS hakobu_control Eigen3::Eigen)
