#!/usr/bin/env bash
# make bench, simulator section: how much faster than real time the
# headless kinematic simulator runs on one core (llvmpipe in the calling
# thread, pinned to one CPU when taskset exists), with and without
# rendering, closed loop through the Vision, Cognition and Locomotion
# objects on the demo scenario; and the walk-response fit behind its
# odometry error.  Targets: >= 10x with rendering, >= 100x without.
# Ratios are simulated seconds per CPU second of the process (the machine
# may be shared; wall-clock ratios are printed too).
# Usage: tools/bench/sim.sh BUILD_DIR MIPS_DIR   Writes build/bench/sim.json.
set -uo pipefail
BUILD=${1:-build/host}
bin="$BUILD/bin/hakobu"
if [ ! -x "$bin" ]; then
  echo "sim bench: $bin is missing (build the host tree first)" >&2
  exit 1
fi
mkdir -p build/bench
pin=""
command -v taskset >/dev/null && pin="taskset -c 0"
export LP_NUM_THREADS=0
status=0
declare -A cpu wall
run() {   # name, args...
  local name=$1; shift
  local out
  out=$($pin "$bin" sim --scenario demo --duration 20 --seed 1 "$@" 2>&1) || { echo "$out"; status=1; return; }
  cpu[$name]=$(echo "$out" | sed -n 's/.*(\([0-9.]*\)x real time per CPU second).*/\1/p')
  wall[$name]=$(echo "$out" | sed -n 's/.* s wall (\([0-9.]*\)x real time).*/\1/p')
}
run render
run render_noshadow --no-shadows
run norender --no-render
printf "%-34s %14s %14s %8s\n" "demo scenario, 20 s, kinematic" "x real (CPU)" "x real (wall)" "target"
printf "%-34s %14s %14s %8s\n" "rendering, shadows (default)" "${cpu[render]:-?}" "${wall[render]:-?}" ">= 10"
printf "%-34s %14s %14s %8s\n" "rendering, no shadows" "${cpu[render_noshadow]:-?}" "${wall[render_noshadow]:-?}" ">= 10"
printf "%-34s %14s %14s %8s\n" "no rendering" "${cpu[norender]:-?}" "${wall[norender]:-?}" ">= 100"
echo
"$bin" sim --fit || status=1
cat > build/bench/sim.json <<JSON
{"section":"sim","scenario":"demo","simulated_s":20,
 "render_shadows":{"x_real_cpu":${cpu[render]:-null},"x_real_wall":${wall[render]:-null}},
 "render_no_shadows":{"x_real_cpu":${cpu[render_noshadow]:-null},"x_real_wall":${wall[render_noshadow]:-null}},
 "no_render":{"x_real_cpu":${cpu[norender]:-null},"x_real_wall":${wall[norender]:-null}},
 "targets":{"render":10,"no_render":100}}
JSON
exit $status
