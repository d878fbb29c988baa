#!/usr/bin/env bash
# make bench, cognition section: the box model's accuracy (single views
# against the merged model, confidently wrong orientations) and its cost on
# synthetic look-arounds, then the replay of the simulator log corpus
# (host-tests/data/sim) against its ground truth.
# Usage: tools/bench/cognition.sh BUILD_DIR MIPS_DIR
# Writes build/bench/cognition.json (synthetic), cognition_replay.json and
# cognition_spread.json (hakobu cogeval over the seeded spread).
set -uo pipefail
BUILD=${1:-build/host}
bin="$BUILD/host-tests/cognition/bench_cognition"
if [ ! -x "$bin" ]; then
  echo "cognition bench: $bin is missing (build the host tree first)" >&2
  exit 1
fi
mkdir -p build/bench
status=0
"$bin" --trials 300 --json build/bench/cognition.json || status=1
replay="$BUILD/host-tests/cognition/test_cognition_replay"
if [ -x "$replay" ]; then
  echo
  echo "cognition: replay of the simulator log corpus against its ground truth"
  HAKOBU_COGNITION_REPLAY_JSON=build/bench/cognition_replay.json "$replay" \
      --gtest_filter='CognitionReplay.*' 2>&1 | grep -E '^(replay of|  median errors)|FAILED|SKIPPED' || status=1
  [ -s build/bench/cognition_replay.json ] || status=1
else
  echo "cognition: $replay not built (no hakobu_replay): replay figures missing"
  status=1
fi
# The spread: 64 MuJoCo scenes (box 150-350 x 80-200 x 50-120 mm, range
# 300-1000 mm, seen from all around) and 24 push positions, each a
# look-around, rendered, logged and replayed through Vision and Cognition.
hk="$BUILD/bin/hakobu"
if [ -x "$hk" ]; then
  echo
  echo "cognition: single views and merged look-arounds over a spread of simulator scenes"
  echo "  (hakobu cogeval --scenes 64 --push 24 --seed 5)"
  "$hk" cogeval --scenes 64 --push 24 --seed 5 --dir build/bench/cogeval \
      --json build/bench/cognition_spread.json || status=1
else
  echo "cognition: $hk not built: spread figures missing"
  status=1
fi
exit $status
