#!/usr/bin/env bash
# Regenerates the simulator's small log corpus in host-tests/data/sim (used by
# host-tests/replay).  Usage: tools/sim/make-corpus.sh [BUILD_DIR]  (default build/host)
set -euo pipefail
BUILD=${1:-build/host}
OUT=host-tests/data/sim
mkdir -p "$OUT"
"$BUILD/bin/hakobu" sim --scenario demo --duration 2 --log-frames-every 4 --seed 1 --log "$OUT/demo_2s.hlog" >/dev/null
"$BUILD/bin/hakobu" sim --scenario goto_front --duration 2 --log-frames-every 4 --seed 2 --log "$OUT/goto_front_2s.hlog" >/dev/null
du -sh "$OUT"
