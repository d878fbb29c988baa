# libFuzzer targets: every tools/fuzz/fuzz_*.cpp, built only in the fuzz
# configuration (tools/run-fuzz.sh: clang, -DHAKOBU_FUZZ=ON, the libraries
# instrumented with -fsanitize=fuzzer-no-link,address,undefined).
#
# A target names what it links and what seeds it on two comment lines:
#   // fuzz-deps: hakobu_log
#   // fuzz-seeds: host-tests/data/log-corpus      (read by run-fuzz.sh)
if(HAKOBU_FUZZ)
  file(GLOB fuzzers CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fuzz_*.cpp)
  foreach(src ${fuzzers})
    get_filename_component(name ${src} NAME_WE)
    file(STRINGS ${src} deps_line REGEX "^// fuzz-deps:")
    string(REGEX REPLACE "^// fuzz-deps:" "" deps "${deps_line}")
    separate_arguments(deps)
    add_executable(${name} ${src})
    target_compile_options(${name} PRIVATE ${HAKOBU_WARNINGS} -fsanitize=fuzzer,address,undefined)
    target_link_options(${name} PRIVATE -fsanitize=fuzzer,address,undefined)
    target_link_libraries(${name} PRIVATE ${deps})
    set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/fuzz)
  endforeach()
endif()
