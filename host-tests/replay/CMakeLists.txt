if(TARGET hakobu_replay)
  hakobu_host_test(test_replay SOURCES test_replay.cpp DEPS hakobu_replay hakobu_sim)
endif()
