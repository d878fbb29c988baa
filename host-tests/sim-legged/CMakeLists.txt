# The simulator's legged mode: the walk engine's joint commands drive the
# legs physically (tools/sim/legged.h).  Host only (MuJoCo).
if(TARGET hakobu_sim AND TARGET hakobu_locomotion_object)
  hakobu_host_test(test_sim_legged SOURCES test_legged.cpp DEPS hakobu_sim hakobu_locomotion_object)
endif()
