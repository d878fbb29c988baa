# Cross build for the ERS-7's 576 MHz MIPS R7000 (MIPS IV, run in 32-bit mode,
# little-endian) with Debian's g++-mipsel-linux-gnu.  Tests run under qemu.
set(CMAKE_SYSTEM_NAME Linux)
set(CMAKE_SYSTEM_PROCESSOR mipsel)
set(CMAKE_C_COMPILER mipsel-linux-gnu-gcc)
set(CMAKE_CXX_COMPILER mipsel-linux-gnu-g++)
set(HAKOBU_MIPS_FLAGS "-march=rm7000 -mtune=rm7000 -mabi=32 -mfp32")
set(CMAKE_C_FLAGS_INIT "${HAKOBU_MIPS_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${HAKOBU_MIPS_FLAGS}")
# Debian's mipsel libraries are MIPS32R2: the ISA flags differ on purpose.
set(CMAKE_EXE_LINKER_FLAGS_INIT "-Wl,--no-warn-mismatch -static")
set(CMAKE_FIND_ROOT_PATH /usr/mipsel-linux-gnu)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE BOTH)
set(CMAKE_CROSSCOMPILING_EMULATOR qemu-mipsel;-L;/usr/mipsel-linux-gnu)
set(CMAKE_CXX_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE_INIT "-O2 -DNDEBUG")
