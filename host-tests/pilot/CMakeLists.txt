hakobu_portable_test(test_pilot SOURCES test_pilot_geometry.cpp test_pilot_machine.cpp test_pilot_pushto.cpp
                     DEPS hakobu_control hakobu_msg)
if(TARGET hakobu_cognition_object)
  hakobu_portable_test(test_pilot_cognition SOURCES test_pilot_cognition.cpp
                       DEPS hakobu_cognition_object hakobu_vision hakobu_control hakobu_hal)
  if(HAKOBU_SANITIZE)
    # The cognition object holds robot-side classes built without RTTI: no
    # vptr checks (they need those classes' typeinfo) in this test.
    target_compile_options(test_pilot_cognition PRIVATE -fno-sanitize=vptr)
  endif()
endif()
if(TARGET hakobu_pilot_eval)
  hakobu_host_test(test_pilot_eval SOURCES test_pilot_eval.cpp DEPS hakobu_pilot_eval)
endif()
if(TARGET hakobu_pilot_eval)
  hakobu_host_test(test_eval_compare SOURCES test_eval_compare.cpp DEPS hakobu_pilot_eval)
endif()
if(TARGET hakobu)
  add_test(NAME hakobu_eval_compare COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_eval_compare_cli.sh $<TARGET_FILE:hakobu>)
endif()
