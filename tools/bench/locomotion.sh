#!/usr/bin/env bash
# make bench, locomotion section: the walk calibration fitted to the real
# walkcal measurements (residuals before and after), and the walk engine's
# commanded-versus-achieved table with the envelope sweep (joint speed use,
# clipping).  Writes build/bench/locomotion.json.
# Usage: tools/bench/locomotion.sh BUILD_DIR MIPS_DIR
set -uo pipefail
BUILD=${1:-build/host}
bin="$BUILD/bin/hakobu"
if [ ! -x "$bin" ]; then
  echo "locomotion bench: $bin is missing (build the host tree first)" >&2
  exit 1
fi
mkdir -p build/bench
status=0
echo "--- hakobu walk calibrate"
if "$bin" walk calibrate; then
  cal=$("$bin" walk calibrate --json) || status=1
else
  echo "(no walkcal data: the calibration figures are skipped)"
  cal=null
fi
echo
echo "--- hakobu walk table"
"$bin" walk table --json-out build/bench/locomotion-ellipse.json || status=1
echo
echo "--- hakobu walk table --locus rectangle"
"$bin" walk table --locus rectangle --json-out build/bench/locomotion-rectangle.json || status=1
ellipse=$(cat build/bench/locomotion-ellipse.json 2>/dev/null)
rectangle=$(cat build/bench/locomotion-rectangle.json 2>/dev/null)
rm -f build/bench/locomotion-ellipse.json build/bench/locomotion-rectangle.json
echo "{\"calibration\":${cal:-null},\"walk\":{\"ellipse\":${ellipse:-null},\"rectangle\":${rectangle:-null}},\"legged_sim\":null}" \
  > build/bench/locomotion.json
exit $status
