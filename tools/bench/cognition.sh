#!/usr/bin/env bash
# make bench, cognition section: the box model's accuracy (single views
# against the merged model, confidently wrong orientations) and its cost.
# Usage: tools/bench/cognition.sh BUILD_DIR MIPS_DIR; writes build/bench/cognition.json.
set -uo pipefail
BUILD=${1:-build/host}
bin="$BUILD/host-tests/cognition/bench_cognition"
if [ ! -x "$bin" ]; then
  echo "cognition bench: $bin is missing (build the host tree first)" >&2
  exit 1
fi
mkdir -p build/bench
"$bin" --trials 300 --json build/bench/cognition.json
