#!/usr/bin/env bash
# tools/run-fuzz.sh BUILD_DIR SECONDS: builds every tools/fuzz/fuzz_*.cpp as a
# libFuzzer target (clang, ASan + UBSan, in its own CMake configuration with
# -DHAKOBU_FUZZ=ON, apart from the normal build) and runs each for SECONDS,
# then prints executions per target.  Fails when a target finds a crash:
# the input is left in BUILD_DIR/artifacts/ (add it, once fixed, to the
# target's regression corpus).
#
# Seeds: the directories a target lists on its `// fuzz-seeds:` line (paths
# from the repository root); tools/fuzz/TARGET.dict, if present, is its
# dictionary.  New inputs go to BUILD_DIR/corpus/TARGET.
set -uo pipefail
BUILD=${1:-build/fuzz}
SECS=${2:-60}
JOBS=${JOBS:-2}
ROOT=$(cd "$(dirname "$0")/.." && pwd)

for tool in clang clang++ cmake; do
  command -v "$tool" >/dev/null || { echo "run-fuzz: $tool not found (make deps)" >&2; exit 1; }
done
SAN="-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S "$ROOT" -B "$BUILD" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DHAKOBU_FUZZ=ON \
  -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCMAKE_C_FLAGS="$SAN" -DCMAKE_CXX_FLAGS="$SAN" >"$BUILD.configure.log" 2>&1 || {
  cat "$BUILD.configure.log" >&2
  echo "run-fuzz: configure failed" >&2
  exit 1
}

targets=()
for src in "$ROOT"/tools/fuzz/fuzz_*.cpp; do
  [ -e "$src" ] && targets+=("$(basename "$src" .cpp)")
done
[ ${#targets[@]} -gt 0 ] || { echo "run-fuzz: no tools/fuzz/fuzz_*.cpp" >&2; exit 1; }
cmake --build "$BUILD" -j "$JOBS" --target "${targets[@]}" || { echo "run-fuzz: build failed" >&2; exit 1; }

mkdir -p "$BUILD/artifacts"
status=0
results=()
for t in "${targets[@]}"; do
  corpus="$BUILD/corpus/$t"
  mkdir -p "$corpus"
  seeds=()
  for d in $(sed -n 's|^// fuzz-seeds:||p' "$ROOT/tools/fuzz/$t.cpp"); do
    [ -d "$ROOT/$d" ] && seeds+=("$ROOT/$d")
  done
  dict=()
  [ -f "$ROOT/tools/fuzz/$t.dict" ] && dict=(-dict="$ROOT/tools/fuzz/$t.dict")
  echo "=== $t: ${SECS}s (seeds: ${seeds[*]:-none})"
  log="$BUILD/$t.log"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    "$BUILD/fuzz/$t" -max_total_time="$SECS" -print_final_stats=1 -timeout=10 -rss_limit_mb=2048 \
    -artifact_prefix="$BUILD/artifacts/$t-" "${dict[@]}" "$corpus" "${seeds[@]}" >"$log" 2>&1
  rc=$?
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  rate=$(sed -n 's/^stat::average_exec_per_sec: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2)
  if [ $rc -ne 0 ]; then
    status=1
    tail -40 "$log"
    results+=("$(printf '%-24s FAILED (exit %d): see %s and %s/artifacts/' "$t" "$rc" "$log" "$BUILD")")
  else
    results+=("$(printf '%-24s %12s execs %8s/s  coverage %6s  corpus %5s files' "$t" "${execs:-?}" "${rate:-?}" \
      "${cov:-?}" "$(ls "$corpus" | wc -l)")")
  fi
done
echo
echo "fuzz results (${SECS}s each):"
printf '  %s\n' "${results[@]}"
exit $status
