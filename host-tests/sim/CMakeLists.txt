if(TARGET hakobu_sim AND TARGET hakobu_locomotion_object)
  hakobu_host_test(test_sim SOURCES test_json.cpp test_geometry.cpp test_camera.cpp test_world.cpp test_simulation.cpp test_walk_model.cpp test_contact.cpp
                   DEPS hakobu_sim hakobu_locomotion_object)
endif()
