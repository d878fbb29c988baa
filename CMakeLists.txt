cmake_minimum_required(VERSION 3.20)
project(hakobu VERSION 0.1 LANGUAGES C CXX)

# Host build: everything.  Cross build for the ERS-7 (cmake/mipsel-ers7.cmake):
# the robot-side libraries and their portable tests only.
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(HAKOBU_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
if(CMAKE_CROSSCOMPILING)
  set(HAKOBU_TARGET ON)
else()
  set(HAKOBU_TARGET OFF)
endif()

include(cmake/hakobu.cmake)
enable_testing()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
if(HAKOBU_TARGET)
  # No mipsel GoogleTest package exists: build Debian's sources with the cross compiler.
  set(INSTALL_GTEST OFF CACHE BOOL "" FORCE)
  add_subdirectory(/usr/src/googletest ${CMAKE_BINARY_DIR}/googletest EXCLUDE_FROM_ALL)
  foreach(t gtest gtest_main gmock)
    if(NOT TARGET GTest::${t})
      add_library(GTest::${t} ALIAS ${t})
    endif()
  endforeach()
else()
  find_package(GTest REQUIRED)
  include(GoogleTest)
endif()

add_subdirectory(hal)
add_subdirectory(firmware)
add_subdirectory(vision)
add_subdirectory(control)
if(NOT HAKOBU_TARGET)
  add_subdirectory(tools)
endif()
add_subdirectory(host-tests)
