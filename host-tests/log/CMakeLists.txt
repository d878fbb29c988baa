hakobu_portable_test(test_log SOURCES test_crc_and_roundtrip.cpp test_damage.cpp test_corpus.cpp
                     DEPS hakobu_log)
if(TARGET hakobu)
  add_test(NAME hakobu_log_info COMMAND sh ${CMAKE_CURRENT_SOURCE_DIR}/test_log_info.sh
           $<TARGET_FILE:hakobu> ${CMAKE_SOURCE_DIR}/host-tests/data/log-corpus)
endif()
