# hal/: the hardware boundary.  hakobu_hal holds the interfaces every backend
# implements and the robot description; backends live in subdirectories
# (host/ on the host, openr/ only where an OPEN-R SDK is installed).
hakobu_robot_library(hakobu_hal SOURCES object.cpp)
hakobu_add_children(${CMAKE_CURRENT_SOURCE_DIR})
