# The Target (box) model and the cognition object.
set(cognition_tests test_target_spec.cpp test_target_infer.cpp test_target_merge.cpp
    test_target_view.cpp test_cognition_object.cpp test_target_aim.cpp test_target_project.cpp test_landmarks.cpp)
hakobu_portable_test(test_cognition SOURCES ${cognition_tests}
  DEPS hakobu_cognition_object hakobu_vision hakobu_config)
if(HAKOBU_SANITIZE)
  # Robot-side classes (the cognition object, projector, aimer) are built
  # without RTTI: UBSan's vptr checks need their typeinfo.
  target_compile_options(test_cognition PRIVATE -fno-sanitize=vptr)
endif()

# The cognition section of `make bench` (tools/bench/cognition.sh runs it).
if(NOT HAKOBU_TARGET)
  add_executable(bench_cognition bench_cognition.cpp)
  target_compile_options(bench_cognition PRIVATE ${HAKOBU_WARNINGS})
  target_link_libraries(bench_cognition PRIVATE hakobu_vision)
endif()

# Replay of the simulator log corpus against its ground truth (host only).
if(TARGET hakobu_replay)
  hakobu_host_test(test_cognition_replay SOURCES test_cognition_replay.cpp DEPS hakobu_replay hakobu_sim)
  if(HAKOBU_SANITIZE)
    target_compile_options(test_cognition_replay PRIVATE -fno-sanitize=vptr)
  endif()
endif()

# The box model over a seeded spread of simulator scenes, rendered at test
# time (host only; fewer scenes under the sanitizers, which run it slower).
if(TARGET hakobu_replay AND TARGET hakobu_sim)
  hakobu_host_test(test_cognition_spread SOURCES test_cognition_spread.cpp DEPS hakobu_replay hakobu_sim)
  if(HAKOBU_SANITIZE)
    target_compile_options(test_cognition_spread PRIVATE -fno-sanitize=vptr)
    target_compile_definitions(test_cognition_spread PRIVATE HAKOBU_SPREAD_SCENES_DEFAULT=16)
  endif()
endif()
