# hakobu_sim: the MuJoCo world, the offscreen head camera, kinematic
# locomotion, the simulated OVirtualRobotComm and scenarios.  Host only.
# (Debian's mujoco CMake package names a missing qhull include directory, so
# the library is found directly.)
find_library(HAKOBU_MUJOCO_LIB mujoco)
find_library(HAKOBU_OSMESA_LIB OSMesa)
find_path(HAKOBU_MUJOCO_INCLUDE mujoco/mujoco.h)
if(HAKOBU_MUJOCO_LIB AND HAKOBU_OSMESA_LIB AND HAKOBU_MUJOCO_INCLUDE)
  # The simulator's geometry is the project's own: camera model (vision) and
  # head/leg kinematics (control), always linked.
  set(sim_deps hakobu_msg hakobu_hal hakobu_vision hakobu_control Eigen3::Eigen ${HAKOBU_MUJOCO_LIB} ${HAKOBU_OSMESA_LIB})
  foreach(lib hakobu_host hakobu_log hakobu_config hakobu_vision_object
              hakobu_cognition_object hakobu_locomotion_object)
    if(TARGET ${lib})
      list(APPEND sim_deps ${lib})
    endif()
  endforeach()
  hakobu_host_library(hakobu_sim GLOB ${CMAKE_CURRENT_SOURCE_DIR} DEPS ${sim_deps})
  target_include_directories(hakobu_sim PUBLIC ${HAKOBU_MUJOCO_INCLUDE})
  target_compile_definitions(hakobu_sim PUBLIC HAKOBU_SCENARIO_DIR="${CMAKE_CURRENT_SOURCE_DIR}/scenarios"
                                             PRIVATE HAKOBU_SHARED_DATA="${HAKOBU_SHARED_DATA}")
else()
  message(WARNING "MuJoCo or OSMesa missing (make deps): no simulator")
endif()
