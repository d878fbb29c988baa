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
# Option errors name the option (cli::parseOptions / parseInteger).
err=$("$HAKOBU" log info --errors many "$CORPUS/good-small.hlog" 2>&1) && fail "--errors many must fail"
echo "$err" | grep -q "hakobu log info: --errors needs a whole number from 0 to 1000000000, not 'many'" ||
  fail "--errors message: $err"
err=$("$HAKOBU" log info --colour "$CORPUS/good-small.hlog" 2>&1) && fail "unknown option must fail"
echo "$err" | grep -q "hakobu log info: unknown option '--colour'" || fail "unknown option message: $err"
err=$("$HAKOBU" log info a.hlog b.hlog 2>&1) && fail "two files must fail"
echo "$err" | grep -q "one FILE only ('a.hlog' and 'b.hlog')" || fail "two files message: $err"
err=$("$HAKOBU" log import only-a-dir 2>&1) && fail "import with one argument must fail"
echo "$err" | grep -q "hakobu log import: needs DIR and OUT.hlog (1 argument given)" || fail "import message: $err"
err=$("$HAKOBU" log export --all a b 2>&1) && fail "export with an option must fail"
echo "$err" | grep -q "hakobu log export: unknown option '--all'" || fail "export message: $err"
err=$("$HAKOBU" version extra 2>&1) && fail "version takes no arguments"
echo "$err" | grep -q "hakobu version: unknown argument 'extra'" || fail "version message: $err"
err=$("$HAKOBU" replay a.hlog b.hlog 2>&1) && fail "replay of two logs must fail"
echo "$err" | grep -q "hakobu replay: one LOG or DIR only ('a.hlog' and 'b.hlog')" || fail "replay message: $err"
err=$("$HAKOBU" replay --frames-out 2>&1) && fail "replay --frames-out without a value must fail"
echo "$err" | grep -q "hakobu replay: --frames-out needs a value" || fail "replay value message: $err"
echo "hakobu log info: ok"
