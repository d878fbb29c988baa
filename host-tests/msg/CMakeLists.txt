hakobu_portable_test(test_msg SOURCES test_messages.cpp test_object.cpp DEPS hakobu_msg)
