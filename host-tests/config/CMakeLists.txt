hakobu_portable_test(test_config SOURCES test_connect_cfg.cpp test_object_cfg.cpp test_stub_cfg.cpp
                     DEPS hakobu_config)
