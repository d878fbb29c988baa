if(TARGET hakobu_sim)
  hakobu_host_test(test_sim SOURCES test_json.cpp test_geometry.cpp test_camera.cpp test_world.cpp
                   DEPS hakobu_sim)
endif()
