if(TARGET hakobu_sim_demo)
  hakobu_host_test(test_demo SOURCES test_demo.cpp DEPS hakobu_sim_demo)
  hakobu_host_test(test_sim_eval SOURCES test_sim_eval.cpp DEPS hakobu_sim_demo)
endif()
