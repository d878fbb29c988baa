# tools/eval: the Pilot's evaluation suite and its plan-level world (host only).
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
hakobu_host_library(hakobu_pilot_eval GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                    DEPS hakobu_control hakobu_log hakobu_msg ${OpenCV_LIBS})
if(TARGET hakobu_pilot_eval)
  target_include_directories(hakobu_pilot_eval SYSTEM PUBLIC ${OpenCV_INCLUDE_DIRS})
endif()
