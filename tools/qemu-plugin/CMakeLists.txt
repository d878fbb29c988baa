# The instruction-counting TCG plugin for qemu-user (make bench).  Host only.
add_library(hakobu_insn_count MODULE insn_count.c)
target_compile_options(hakobu_insn_count PRIVATE -Wall -Wextra -Werror -fvisibility=hidden)
set_target_properties(hakobu_insn_count PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
