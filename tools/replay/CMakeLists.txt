# hakobu_replay: deterministic replay of hakobu logs and image sequences
# through the Vision and Cognition objects; image-sequence import/export.
# Host only.  (hakobu_sim is defined after this directory; linking it by name
# is resolved when CMake generates.)
if(TARGET hakobu_imageio)
  hakobu_host_library(hakobu_replay GLOB ${CMAKE_CURRENT_SOURCE_DIR}
                      DEPS hakobu_sim hakobu_imageio hakobu_log hakobu_host hakobu_vision_object
                           hakobu_cognition_object)
  target_compile_definitions(hakobu_replay PRIVATE HAKOBU_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
endif()
