# Build rules shared by every hakobu directory.
#
#   hakobu_robot_library(NAME [SOURCES...] [GLOB dir] [DEPS libs...])
#       Code that runs on the ERS-7: built for host and mipsel, with no
#       exceptions or RTTI, warnings as errors.
#   hakobu_host_library(NAME ...)   host-only code (tools, simulator)
#   hakobu_portable_test(NAME SOURCES... DEPS...)  runs on host, under ASan,
#       and under qemu-mipsel
#   hakobu_host_test(NAME SOURCES... DEPS...)      host only

set(HAKOBU_SHARED_DATA "${CMAKE_SOURCE_DIR}/../shared/data" CACHE PATH
    "Real ERS-7 data (../shared/data); tests that need it skip when absent")

set(HAKOBU_WARNINGS -Wall -Wextra -Wpedantic -Werror)
add_compile_options(-ffp-contract=off)   # same floating-point results on host and MIPS
if(HAKOBU_SANITIZE)
  # No vptr checks: host tools use robot-side classes built with -fno-rtti,
  # whose typeinfo the check would need.
  add_compile_options(-fsanitize=address,undefined -fno-sanitize=vptr -fno-omit-frame-pointer
                      -fno-sanitize-recover=undefined)
  add_link_options(-fsanitize=address,undefined)
endif()

function(_hakobu_lib NAME KIND)
  cmake_parse_arguments(A "" "GLOB" "SOURCES;DEPS" ${ARGN})
  set(srcs ${A_SOURCES})
  if(A_GLOB)
    file(GLOB globbed CONFIGURE_DEPENDS ${A_GLOB}/*.cpp)
    list(APPEND srcs ${globbed})
  endif()
  if(srcs)
    add_library(${NAME} STATIC ${srcs})
    target_compile_options(${NAME} PRIVATE ${HAKOBU_WARNINGS})
    if(KIND STREQUAL "robot")
      target_compile_options(${NAME} PRIVATE -fno-exceptions -fno-rtti)
    endif()
    target_include_directories(${NAME} PUBLIC ${CMAKE_SOURCE_DIR})
    target_link_libraries(${NAME} PUBLIC ${A_DEPS})
  else()
    add_library(${NAME} INTERFACE)
    target_include_directories(${NAME} INTERFACE ${CMAKE_SOURCE_DIR})
    target_link_libraries(${NAME} INTERFACE ${A_DEPS})
  endif()
endfunction()

function(hakobu_robot_library NAME)
  _hakobu_lib(${NAME} robot ${ARGN})
endfunction()

function(hakobu_host_library NAME)
  if(NOT HAKOBU_TARGET)
    _hakobu_lib(${NAME} host ${ARGN})
  endif()
endfunction()

function(_hakobu_test NAME)
  cmake_parse_arguments(A "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${NAME} ${A_SOURCES})
  target_compile_options(${NAME} PRIVATE ${HAKOBU_WARNINGS})
  target_compile_definitions(${NAME} PRIVATE
      HAKOBU_SHARED_DATA="${HAKOBU_SHARED_DATA}"
      HAKOBU_SOURCE_DIR="${CMAKE_SOURCE_DIR}"
      HAKOBU_TEST_DATA="${CMAKE_SOURCE_DIR}/host-tests/data")
  target_link_libraries(${NAME} PRIVATE ${A_DEPS} GTest::gtest GTest::gtest_main)
  if(HAKOBU_TARGET)
    # One ctest entry per binary: discovering cases would start qemu per case.
    add_test(NAME ${NAME} COMMAND ${NAME})
  else()
    gtest_discover_tests(${NAME} DISCOVERY_MODE PRE_TEST DISCOVERY_TIMEOUT 60
                         PROPERTIES TIMEOUT 600)
  endif()
endfunction()

function(hakobu_portable_test NAME)
  _hakobu_test(${NAME} ${ARGN})
endfunction()

function(hakobu_host_test NAME)
  if(NOT HAKOBU_TARGET)
    _hakobu_test(${NAME} ${ARGN})
  endif()
endfunction()

# Every host-tests/<area>/ with its own CMakeLists.txt is added.
function(hakobu_add_children DIR)
  file(GLOB children RELATIVE ${DIR} CONFIGURE_DEPENDS ${DIR}/*/CMakeLists.txt)
  list(SORT children)
  foreach(child ${children})
    get_filename_component(sub ${child} DIRECTORY)
    add_subdirectory(${DIR}/${sub})
  endforeach()
endfunction()
