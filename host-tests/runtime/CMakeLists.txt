hakobu_host_test(test_runtime SOURCES test_objects.h test_wiring.cpp test_queues.cpp test_loops.cpp
                 test_stub_check.cpp DEPS hakobu_host hakobu_log hakobu_msg)
