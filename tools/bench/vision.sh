#!/usr/bin/env bash
# make bench, vision section: MIPS instructions per frame and stage, counted
# exactly under qemu-mipsel with the TCG plugin (tools/qemu-plugin) on the
# R7000-flag build; the OpenCV reference pipeline against hakobu's in
# x86-64 instructions (qemu-x86_64, same plugin, same frames) and host time
# (one process, one thread); endpoint accuracy of both on synthetic frames
# with exact truth.  Frames: the synthetic benchmark set plus the real ones
# in ../shared/data/ers7/frames when present.
# Usage: tools/bench/vision.sh BUILD_DIR MIPS_DIR; writes build/bench/vision.json
# (BENCH_OUT=DIR: DIR/vision.json and DIR/vision/, for a run beside make bench).
set -uo pipefail
BUILD=${1:-build/host} MIPS=${2:-build/mipsel}
plugin="$BUILD/lib/libhakobu_insn_count.so"
host_insns="$BUILD/host-tests/vision/bench_vision_insns"
mips_insns="$MIPS/host-tests/vision/bench_vision_insns"
opencv="$BUILD/host-tests/vision/bench_vision_opencv"
for f in "$plugin" "$host_insns" "$mips_insns" "$opencv"; do
  if [ ! -e "$f" ]; then
    echo "vision bench: $f is missing (make host target)" >&2
    exit 1
  fi
done
out=${BENCH_OUT:-build/bench}
work=$out/vision
mkdir -p "$work"
rm -f "$work"/*.raw "$work"/*.txt
data=$(cd "$(dirname "$0")/../.." && pwd)/../shared/data/ers7
real=()
if [ -f "$data/7general.tm" ]; then
  mapfile -t raws < <("$opencv" prepare "$work")
  [ ${#raws[@]} -gt 0 ] && real=(--tm "$data/7general.tm" --col "$data/default.col" "${raws[@]}")
else
  echo "vision bench: no real frames at $data (synthetic frames only)"
fi
qemu-mipsel -L /usr/mipsel-linux-gnu -plugin "$plugin,out=$work/mips.txt" "$mips_insns" "${real[@]}" \
  > "$work/mips.out" || { echo "vision bench: qemu-mipsel run failed" >&2; exit 1; }
if [ ${#real[@]} -gt 0 ]; then   # the real frames alone, for the table; and with regions of every class
  qemu-mipsel -L /usr/mipsel-linux-gnu -plugin "$plugin,out=$work/mips_real.txt" "$mips_insns" --no-synthetic \
    "${real[@]}" > /dev/null || { echo "vision bench: qemu-mipsel run failed" >&2; exit 1; }
  qemu-mipsel -L /usr/mipsel-linux-gnu -plugin "$plugin,out=$work/mips_real_all.txt" "$mips_insns" --no-synthetic \
    --all-classes "${real[@]}" > /dev/null || { echo "vision bench: qemu-mipsel run failed" >&2; exit 1; }
fi
qemu-x86_64 -plugin "$plugin,out=$work/x86_hakobu.txt" "$host_insns" "${real[@]}" \
  > "$work/x86_hakobu.out" || { echo "vision bench: qemu-x86_64 hakobu run failed" >&2; exit 1; }
qemu-x86_64 -plugin "$plugin,out=$work/x86_opencv.txt" "$opencv" count-opencv "${real[@]}" \
  > /dev/null || { echo "vision bench: qemu-x86_64 OpenCV run failed" >&2; exit 1; }
# The same results on both machines (a digest of every segment and region count).
if ! cmp -s "$work/mips.out" "$work/x86_hakobu.out"; then
  echo "vision bench: MIPS and host results differ:" >&2
  cat "$work/mips.out" "$work/x86_hakobu.out" >&2
  exit 1
fi
echo "MIPS and host results identical: $(cat "$work/mips.out")"
"$opencv" report --mips "$work/mips.txt" --x86-hakobu "$work/x86_hakobu.txt" \
  --x86-opencv "$work/x86_opencv.txt" --json "$out/vision.json" \
  $([ -f "$work/mips_real.txt" ] && echo --mips-real "$work/mips_real.txt") \
  $([ -f "$work/mips_real_all.txt" ] && echo --mips-real-all "$work/mips_real_all.txt") "${real[@]}"
