# hal/openr cannot be built without the OPEN-R SDK; this type-checks it with
# the ERS-7 cross compiler against test-only stand-ins of the SDK headers.
if(NOT HAKOBU_TARGET)
  find_program(HAKOBU_MIPSEL_CXX mipsel-linux-gnu-g++)
  if(HAKOBU_MIPSEL_CXX)
    add_test(NAME openr_glue_syntax
             COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/syntax_check.sh ${CMAKE_SOURCE_DIR}
                     ${HAKOBU_MIPSEL_CXX} ${CMAKE_CURRENT_BINARY_DIR}/syntax)
    set_tests_properties(openr_glue_syntax PROPERTIES TIMEOUT 300)
  else()
    message(STATUS "host-tests/openr: mipsel-linux-gnu-g++ not found; the OPEN-R glue syntax check is skipped")
  endif()
endif()
