#!/usr/bin/env bash
# make bench, pilot section: a smaller run of the Pilot's evaluation suites
# (hakobu eval) with the results tables; writes build/bench/pilot.json.
# The full runs quoted in issue 8 use --trials 200 (see README).
# Usage: tools/bench/pilot.sh BUILD_DIR MIPS_DIR
set -uo pipefail
BUILD=${1:-build/host}
TRIALS=${PILOT_BENCH_TRIALS:-50}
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
  echo "--- hakobu eval --suite $suite --trials $TRIALS --seed 1"
  start=$(date +%s.%N)
  if ! "$bin" eval --suite "$suite" --trials "$TRIALS" --seed 1 --report "build/bench/pilot-$suite"; then
    status=1
    continue
  fi
  end=$(date +%s.%N)
  one=$("$bin" eval --suite "$suite" --trials "$TRIALS" --seed 1 --json 2>/dev/null) || status=1
  awk -v a="$start" -v b="$end" -v n="$TRIALS" 'BEGIN { printf "wall: %.2f s for %d trials\n", b - a, n }'
  json="$json$sep$one"
  sep=","
done
echo "$json]" > build/bench/pilot.json
exit $status
