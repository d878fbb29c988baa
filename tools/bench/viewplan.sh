#!/usr/bin/env bash
# make bench, view-planning section: over N seeded partial-view starts in
# the MuJoCo closed loop with the real head (a third each: one end out of
# the image, box close and wide, box off to one side near the pan limit),
# the fraction the head's looks complete, head moves needed, time to
# complete and the final model's errors against the truth.
# Usage: tools/bench/viewplan.sh BUILD_DIR [MIPS_DIR] (VIEWPLAN_STARTS=N, default 24)
set -uo pipefail
BUILD=${1:-build/host}
bin="$BUILD/host-tests/viewplan/bench_viewplan"
if [ ! -x "$bin" ]; then
  echo "viewplan bench: $bin is missing (build the host tree with the simulator first)" >&2
  exit 1
fi
"$bin" "${VIEWPLAN_STARTS:-24}" 1
