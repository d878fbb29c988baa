#!/usr/bin/env bash
# make bench, pilot section: a smaller run of the Pilot's evaluation suites
# (hakobu eval) in the MuJoCo simulator (kinematic mode, the default world),
# and in the plan-level world for the planner alone; prints the results
# tables and writes build/bench/pilot.json (one object per suite, sim world)
# and build/bench/pilot-SUITE/ (report.md, trials.csv, trajectories.png, errors.png).
# The full runs quoted in issue 8 use --trials 200 (see README).
# Usage: tools/bench/pilot.sh BUILD_DIR MIPS_DIR
#   PILOT_BENCH_TRIALS   MuJoCo trials per suite (default 10: about 3.5 min CPU in all; pushto trials cost most)
#   PILOT_BENCH_PLAN     plan-world trials per suite (default 50; 0: skip)
#   PILOT_BENCH_JOBS     worker processes (default 2)
set -uo pipefail
BUILD=${1:-build/host}
TRIALS=${PILOT_BENCH_TRIALS:-10}
PLAN=${PILOT_BENCH_PLAN:-50}
JOBS=${PILOT_BENCH_JOBS:-2}
bin="$BUILD/bin/hakobu"
if [ ! -x "$bin" ]; then
  echo "pilot bench: $bin is missing (build the host tree first)" >&2
  exit 1
fi
mkdir -p build/bench
status=0
json="["
sep=""
for suite in goto push pushto faults; do
  echo "--- hakobu eval --suite $suite --trials $TRIALS --seed 1 --jobs $JOBS (MuJoCo, kinematic)"
  start=$(date +%s.%N)
  if ! "$bin" eval --suite "$suite" --trials "$TRIALS" --seed 1 --jobs "$JOBS" --report "build/bench/pilot-$suite" </dev/null; then
    status=1
    continue
  fi
  end=$(date +%s.%N)
  awk -v a="$start" -v b="$end" -v n="$TRIALS" 'BEGIN { printf "wall: %.1f s for %d trials\n", b - a, n }'
  json="$json$sep$(cat "build/bench/pilot-$suite/result.json")"
  sep=","
done
# The same push and pushto trials with floor landmarks (a 500 mm grid of
# orange tape the robot is given as its map): against the rows above.
for suite in push pushto; do
  echo "--- hakobu eval --suite $suite --trials $TRIALS --seed 1 --jobs $JOBS --landmarks floor (MuJoCo, kinematic)"
  if ! "$bin" eval --suite "$suite" --trials "$TRIALS" --seed 1 --jobs "$JOBS" --landmarks floor \
       --report "build/bench/pilot-$suite-landmarks" </dev/null; then
    status=1
    continue
  fi
  json="$json$sep$(sed 's/^{/{"landmarks":"floor",/' "build/bench/pilot-$suite-landmarks/result.json")"
done
echo "$json]" > build/bench/pilot.json
if [ "$PLAN" -gt 0 ]; then
  for suite in goto push pushto faults; do
    echo "--- hakobu eval --suite $suite --trials $PLAN --seed 1 --world plan"
    "$bin" eval --suite "$suite" --trials "$PLAN" --seed 1 --world plan </dev/null | tail -n +2 || status=1
  done
fi
# CPU of the children (MuJoCo trials run in worker processes).
awk '{ printf "pilot bench CPU: %.1f s (children)\n", ($16 + $17) / 100 }' /proc/$$/stat
exit $status
