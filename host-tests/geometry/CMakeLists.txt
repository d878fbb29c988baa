# Geometry: Pose2D, frames, head and leg kinematics (test_geometry, control
# only) and the camera model (test_camera, needs vision).
hakobu_portable_test(test_geometry
  SOURCES test_pose2d.cpp test_frames.cpp test_head.cpp test_legs.cpp
  DEPS hakobu_control Eigen3::Eigen)
hakobu_portable_test(test_camera
  SOURCES test_camera.cpp
  DEPS hakobu_vision hakobu_control Eigen3::Eigen)
