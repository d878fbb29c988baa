# hal/host: the OPEN-R object runtime on the host (queues, wiring from
# CONNECT.CFG, life cycle, the simulated-clock and real-time loops) and the
# host transports of robot-side services (tcp_console: the debug console
# over TCP).  Host only.
find_package(Threads REQUIRED)
hakobu_host_library(hakobu_host
  SOURCES queue.cpp runtime.cpp timers.cpp sim_loop.cpp realtime_loop.cpp stub_check.cpp tcp_console.cpp
  DEPS hakobu_config hakobu_hal hakobu_console Threads::Threads)
