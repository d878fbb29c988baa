hakobu_portable_test(test_log SOURCES test_crc_and_roundtrip.cpp test_damage.cpp test_corpus.cpp
                     DEPS hakobu_log)
