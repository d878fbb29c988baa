# The Target (box) model and the cognition object.
hakobu_portable_test(test_cognition
  SOURCES test_target_spec.cpp test_target_infer.cpp test_target_merge.cpp test_target_view.cpp
          test_cognition_object.cpp
  DEPS hakobu_cognition_object hakobu_vision hakobu_config)
