# hal/openr: the four objects as OPEN-R objects (.BIN files for the Memory
# Stick).  Needs an installed OPEN-R SDK: configure with
#   -DOPENRSDK_ROOT=/usr/local/OPEN_R_SDK   (or the environment variable)
# and, since the SDK's own gcc 3.3 predates C++17, a C++17 mipsel compiler
# for the Aperios ABI in HAKOBU_OPENR_CXX (default: the SDK's mipsel-linux-g++).
# Without the SDK this directory is skipped and says so; everything else builds.
# Outputs: ${CMAKE_BINARY_DIR}/openr/{VISION,COGNIT,LOCOMO,CONSOLE}.BIN,
# target hakobu_openr_bins (what `make ms` copies into OPEN-R/MW/OBJS).
if(NOT OPENRSDK_ROOT AND DEFINED ENV{OPENRSDK_ROOT})
  set(OPENRSDK_ROOT $ENV{OPENRSDK_ROOT})
endif()
if(HAKOBU_TARGET OR NOT OPENRSDK_ROOT OR NOT EXISTS "${OPENRSDK_ROOT}/OPEN_R/include")
  if(NOT HAKOBU_TARGET)
    message(STATUS "hal/openr: skipped: OPENRSDK_ROOT does not point at an installed OPEN-R SDK "
                   "(\"${OPENRSDK_ROOT}\"), so the robot's .BIN objects are not built; "
                   "make ms assembles the Memory Stick tree without them")
  endif()
  return()
endif()

set(HAKOBU_OPENR_CXX "${OPENRSDK_ROOT}/bin/mipsel-linux-g++" CACHE FILEPATH "C++17 compiler for OPEN-R objects")
set(openr_include -I${OPENRSDK_ROOT}/OPEN_R/include -I${OPENRSDK_ROOT}/OPEN_R/include/R4000
                  -I${OPENRSDK_ROOT}/OPEN_R/include/MCOOP)
set(openr_flags -std=c++17 -O2 -fno-exceptions -fno-rtti -ffp-contract=off ${openr_include}
                -I${CMAKE_SOURCE_DIR} -isystem /usr/include/eigen3)
set(openr_libs -L${OPENRSDK_ROOT}/OPEN_R/lib -lObjectComm -lOPENR -lInternet -lantMCOOP)
set(openr_out ${CMAKE_BINARY_DIR}/openr)

# The robot libraries are compiled again with the OPEN-R compiler, so this
# runs once every directory has defined its targets.
function(hakobu_openr_objects)
  set(libs hakobu_hal hakobu_msg hakobu_config hakobu_log hakobu_vision hakobu_control
           hakobu_vision_object hakobu_cognition_object hakobu_locomotion_object hakobu_setup hakobu_console)
  set(lib_sources)
  foreach(lib ${libs})
    if(TARGET ${lib})
      get_target_property(type ${lib} TYPE)
      if(NOT type STREQUAL "INTERFACE_LIBRARY")
        get_target_property(srcs ${lib} SOURCES)
        get_target_property(dir ${lib} SOURCE_DIR)
        foreach(s ${srcs})
          if(IS_ABSOLUTE ${s})
            list(APPEND lib_sources ${s})
          else()
            list(APPEND lib_sources ${dir}/${s})
          endif()
        endforeach()
      endif()
    endif()
  endforeach()
  set(bins)
  foreach(spec Vision:vision:VISION Cognition:cognition:COGNIT Locomotion:locomotion:LOCOMO Console:console:CONSOLE)
    string(REPLACE ":" ";" parts ${spec})
    list(GET parts 0 obj)
    list(GET parts 1 dir)
    list(GET parts 2 bin)
    set(work ${openr_out}/${obj})
    set(extra ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/${obj}.extra)
    set(cat_extra "")
    if(EXISTS ${extra})
      set(cat_extra ${extra})
    endif()
    set(glue ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/${obj}.cc ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/port_bridge.cpp)
    if(obj STREQUAL "Console")
      list(APPEND glue ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/ant_console.cpp)
    endif()
    set(objs)
    foreach(s ${glue} ${lib_sources})
      get_filename_component(n ${s} NAME_WE)
      string(MD5 h ${s})
      string(SUBSTRING ${h} 0 8 h)
      set(o ${work}/${n}-${h}.o)
      add_custom_command(OUTPUT ${o} DEPENDS ${s} ${work}/def.h
                         COMMAND ${HAKOBU_OPENR_CXX} ${openr_flags} -I${work} -c ${s} -o ${o} VERBATIM)
      list(APPEND objs ${o})
    endforeach()
    # stubgen2 makes ${obj}Stub.cc, def.h and entry.h from the object's stub.cfg.
    add_custom_command(OUTPUT ${work}/def.h ${work}/${obj}Stub.cc
                       DEPENDS ${CMAKE_SOURCE_DIR}/firmware/${dir}/stub.cfg ${cat_extra}
                       COMMAND ${CMAKE_COMMAND} -E make_directory ${work}
                       COMMAND sh -c "cat ${CMAKE_SOURCE_DIR}/firmware/${dir}/stub.cfg ${cat_extra} > stub.cfg"
                       COMMAND ${OPENRSDK_ROOT}/OPEN_R/bin/stubgen2 stub.cfg
                       WORKING_DIRECTORY ${work} VERBATIM)
    add_custom_command(OUTPUT ${work}/${obj}Stub.o DEPENDS ${work}/${obj}Stub.cc
                       COMMAND ${HAKOBU_OPENR_CXX} ${openr_flags} -I${work} -c ${work}/${obj}Stub.cc
                               -o ${work}/${obj}Stub.o VERBATIM)
    add_custom_command(OUTPUT ${openr_out}/${bin}.BIN
                       DEPENDS ${work}/${obj}Stub.o ${objs} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/${obj}.ocf
                       COMMAND ${OPENRSDK_ROOT}/OPEN_R/bin/mkbin -p ${OPENRSDK_ROOT} -o ${work}/${obj}.bin
                               ${work}/${obj}Stub.o ${objs} ${CMAKE_CURRENT_FUNCTION_LIST_DIR}/${obj}.ocf ${openr_libs}
                       COMMAND ${OPENRSDK_ROOT}/bin/mipsel-linux-strip ${work}/${obj}.bin
                       COMMAND ${CMAKE_COMMAND} -E copy ${work}/${obj}.bin ${openr_out}/${bin}.BIN VERBATIM)
    list(APPEND bins ${openr_out}/${bin}.BIN)
  endforeach()
  add_custom_target(hakobu_openr_bins ALL DEPENDS ${bins})
endfunction()
message(STATUS "hal/openr: building the OPEN-R objects with ${HAKOBU_OPENR_CXX} against ${OPENRSDK_ROOT}")
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL hakobu_openr_objects)
