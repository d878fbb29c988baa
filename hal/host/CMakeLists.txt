# hal/host: the OPEN-R object runtime on the host (queues, wiring from
# CONNECT.CFG, life cycle, the simulated-clock and real-time loops).
# Host only.  Other host backends in this directory (tcp_console.cpp) are
# not part of hakobu_host: their owners add them to a library of their own.
find_package(Threads REQUIRED)
hakobu_host_library(hakobu_host
  SOURCES queue.cpp runtime.cpp timers.cpp sim_loop.cpp realtime_loop.cpp
  DEPS hakobu_config hakobu_hal Threads::Threads)
