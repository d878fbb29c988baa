#!/usr/bin/env bash
# make bench, cognition section: the box model's accuracy (single views
# against the merged model, confidently wrong orientations) and its cost on
# synthetic look-arounds, then the replay of the simulator log corpus
# (host-tests/data/sim) against its ground truth.
# Usage: tools/bench/cognition.sh BUILD_DIR MIPS_DIR
# Writes build/bench/cognition.json (synthetic) and cognition_replay.json.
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
exit $status
