# Memory Stick tooling: WLAN settings, the tree check (a test per fault),
# flashing into FAT images with mtools and into folders, cuts at every step,
# and the `hakobu ms` command and tools/make-ms.sh end to end.
hakobu_host_test(test_ms SOURCES test_wlan.cpp test_check.cpp test_flash.cpp test_ms_cli.cpp DEPS hakobu_ms)
if(TARGET hakobu_ms)
  target_compile_definitions(test_ms PRIVATE HAKOBU_CLI="$<TARGET_FILE:hakobu>")
  add_dependencies(test_ms hakobu)
endif()
