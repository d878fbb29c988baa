# The debug console: language tests (portable: host, ASan, qemu) and TCP tests
# over loopback, including the real telnet client driven by expect (host).
hakobu_portable_test(test_console SOURCES test_console.cpp DEPS hakobu_console hakobu_control)

if(NOT HAKOBU_TARGET)
  # hal/host/tcp_console.cpp is part of hakobu_host where that library exists.
  if(TARGET hakobu_host)
    set(tcp_console_parts DEPS hakobu_console hakobu_host)
  else()
    set(tcp_console_parts ${CMAKE_SOURCE_DIR}/hal/host/tcp_console.cpp DEPS hakobu_console)
  endif()
  hakobu_host_test(test_console_tcp SOURCES test_console_tcp.cpp ${tcp_console_parts})
  find_program(HAKOBU_EXPECT expect)
  find_program(HAKOBU_TELNET telnet)
  target_compile_definitions(test_console_tcp PRIVATE
      HAKOBU_EXPECT="${HAKOBU_EXPECT}" HAKOBU_TELNET="${HAKOBU_TELNET}"
      HAKOBU_CONSOLE_EXPECT_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/telnet_session.exp")
endif()
