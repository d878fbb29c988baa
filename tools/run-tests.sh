#!/usr/bin/env bash
# make test: every test suite hakobu has, failing when any of them fails.
#   1. host build, unit + replay tests (ctest)
#   2. the portable tests cross-built for the ERS-7 and run under qemu-mipsel
#   3. the same host tests under ASan+UBSan
set -uo pipefail
BUILD=$1 ASAN=$2 MIPS=$3 JOBS=$4
status=0
step() { echo; echo "=== $1"; }
step "host build and tests ($BUILD)"
make --no-print-directory unit-test BUILD="$BUILD" JOBS="$JOBS" || status=1
step "ERS-7 (mipsel) build and tests under qemu ($MIPS)"
make --no-print-directory target-test MIPS="$MIPS" JOBS="$JOBS" || status=1
step "AddressSanitizer + UndefinedBehaviorSanitizer ($ASAN)"
make --no-print-directory sanitize ASAN="$ASAN" JOBS="$JOBS" || status=1
echo
if [ $status -eq 0 ]; then echo "make test: all suites passed"; else echo "make test: FAILED (see above)"; fi
exit $status
