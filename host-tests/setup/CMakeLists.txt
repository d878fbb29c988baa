# What the robot's objects read from the Memory Stick at start-up (firmware/setup).
hakobu_portable_test(test_setup SOURCES test_stick_setup.cpp DEPS hakobu_setup)
if(HAKOBU_SANITIZE)
  target_compile_options(test_setup PRIVATE -fno-sanitize=vptr)   # robot-side classes have no RTTI
endif()
