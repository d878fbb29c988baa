#!/bin/sh
# `hakobu log info` on the corpus: summary lines, error offsets, exit codes,
# and errors that name the file.   test_log_info.sh HAKOBU CORPUS_DIR
HAKOBU=$1
CORPUS=$2
fail() { echo "FAIL: $*"; exit 1; }
out=$("$HAKOBU" log info --strict "$CORPUS/good-small.hlog") || fail "good log: exit $?"
echo "$out" | grep -q "records: 6 good, 0 errors" || fail "good log: $out"
echo "$out" | grep -q "duration: 0.005000 s" || fail "good log duration: $out"
echo "$out" | grep -Eq "^ +9 +Odometry +1 +56 +2$" || fail "good log per-type counts: $out"
out=$("$HAKOBU" log info "$CORPUS/truncated-tail.hlog") || fail "damaged log without --strict: exit $?"
echo "$out" | grep -q "records: 4 good, 1 errors" || fail "truncated: $out"
echo "$out" | grep -q "truncated-tail.hlog: offset 743: truncated record" || fail "truncated offset: $out"
"$HAKOBU" log info --strict "$CORPUS/truncated-tail.hlog" >/dev/null && fail "--strict must fail on errors"
err=$("$HAKOBU" log info /nonexistent/x.hlog 2>&1) && fail "missing file must fail"
echo "$err" | grep -q "cannot read '/nonexistent/x.hlog'" || fail "missing file message: $err"
"$HAKOBU" log --help | grep -q "info" || fail "log --help lists info"
"$HAKOBU" log bogus 2>/dev/null && fail "unknown subcommand must fail"
echo "hakobu log info: ok"
