# hakobu_sim_demo: `hakobu demo --world sim` (make demo): the demo scenario in
# the MuJoCo closed loop, its summary, trajectory plot and annotated frames
# from the log's ground truth.  Host only; needs the simulator and replay.
# (This directory sorts after sim/, so their targets exist here.)
if(TARGET hakobu_sim AND TARGET hakobu_replay AND TARGET hakobu_pilot_eval)
  find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
  hakobu_host_library(hakobu_sim_demo GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPS hakobu_sim hakobu_replay hakobu_pilot_eval hakobu_log hakobu_msg ${OpenCV_LIBS})
  target_include_directories(hakobu_sim_demo SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
  target_compile_definitions(hakobu_sim_demo PRIVATE HAKOBU_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
