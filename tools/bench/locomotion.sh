#!/usr/bin/env bash
# make bench, locomotion section: the walk calibration fitted to the real
# walkcal measurements (residuals before and after), and the walk engine's
# commanded-versus-achieved table with the envelope sweep (joint speed use,
# clipping), the walk engine in the simulator's legged mode (commanded
# versus achieved from the simulated body, as ratios; the calibration table
# build/bench/legged3fsr.txt), the same grid walked compensated by that
# table (hakobu walk measure --walkcal) and the legged mode's simulation
# speed beside the kinematic mode's.  Writes build/bench/locomotion.json.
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
echo
echo "--- hakobu walk measure --legged (the walk engine in the simulator's legged mode)"
# Exit 3 means some command missed the 20 % target: a figure, not a failure.
"$bin" walk measure --legged --out build/bench/legged3fsr.txt --json-out build/bench/locomotion-legged.json
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then status=1; fi
echo
echo "--- hakobu walk measure --legged --walkcal build/bench/legged3fsr.txt (compensated by the table just measured)"
"$bin" walk measure --legged --walkcal build/bench/legged3fsr.txt --json-out build/bench/locomotion-legged-cal.json
rc=$?
if [ $rc -ne 0 ] && [ $rc -ne 3 ]; then status=1; fi
echo
echo "--- simulator speed, the same machine and run: kinematic mode (walk_square, no rendering)"
kin=$("$bin" sim --scenario walk_square --no-render --duration 20 2>&1 | grep -o '[0-9.]*x real time per CPU second' | head -1)
leg=$(grep -o '"sim_s_per_cpu_s":[0-9.]*' build/bench/locomotion-legged.json 2>/dev/null | cut -d: -f2)
echo "kinematic mode: ${kin:-?}; legged mode (physics, no rendering): ${leg:-?}x real time per CPU second"
legged=$(cat build/bench/locomotion-legged.json 2>/dev/null)
legged_cal=$(cat build/bench/locomotion-legged-cal.json 2>/dev/null)
ellipse=$(cat build/bench/locomotion-ellipse.json 2>/dev/null)
rectangle=$(cat build/bench/locomotion-rectangle.json 2>/dev/null)
rm -f build/bench/locomotion-ellipse.json build/bench/locomotion-rectangle.json build/bench/locomotion-legged.json \
  build/bench/locomotion-legged-cal.json
echo "{\"calibration\":${cal:-null},\"walk\":{\"ellipse\":${ellipse:-null},\"rectangle\":${rectangle:-null}},\"legged_sim\":${legged:-null},\"legged_sim_compensated\":${legged_cal:-null}}" \
  > build/bench/locomotion.json
exit $status
