# View planning in the MuJoCo closed loop with the real head kinematics
# (host only: links the simulator).  The harness is shared with the bench.
if(TARGET hakobu_sim AND TARGET hakobu_cognition_object AND TARGET hakobu_locomotion_object)
  add_library(hakobu_viewplan_run STATIC viewplan_run.cpp)
  target_compile_options(hakobu_viewplan_run PRIVATE ${HAKOBU_WARNINGS})
  target_compile_definitions(hakobu_viewplan_run PRIVATE HAKOBU_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
  target_include_directories(hakobu_viewplan_run PUBLIC ${CMAKE_SOURCE_DIR})
  target_link_libraries(hakobu_viewplan_run PUBLIC hakobu_sim hakobu_cognition_object hakobu_locomotion_object)
  if(HAKOBU_SANITIZE)
    # Robot-side classes are built without RTTI: no UBSan vptr checks.
    target_compile_options(hakobu_viewplan_run PRIVATE -fno-sanitize=vptr)
  endif()
  hakobu_host_test(test_viewplan SOURCES test_viewplan.cpp DEPS hakobu_viewplan_run)
  if(HAKOBU_SANITIZE)
    target_compile_options(test_viewplan PRIVATE -fno-sanitize=vptr)
  endif()
  # The view-planning section of `make bench` (tools/bench/viewplan.sh).
  add_executable(bench_viewplan bench_viewplan.cpp)
  target_compile_options(bench_viewplan PRIVATE ${HAKOBU_WARNINGS})
  target_link_libraries(bench_viewplan PRIVATE hakobu_viewplan_run)
endif()
