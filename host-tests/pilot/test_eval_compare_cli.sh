#!/bin/sh
# `hakobu eval --compare` on two plan-world runs: the report holds trials.csv,
# the comparison prints both rates with intervals and the trials that went
# the other way; runs of another seed, and bad arguments, are refused.
#   test_eval_compare_cli.sh HAKOBU
HAKOBU=$1
fail() { echo "FAIL: $*"; exit 1; }
dir=$(mktemp -d /tmp/hakobu-compare-cli-XXXXXX) || fail "mktemp"
trap 'rm -rf "$dir"' EXIT
out=$("$HAKOBU" eval --suite push --world plan --trials 12 --seed 5 --report "$dir/a" 2>/dev/null) || fail "run a: exit $?"
echo "$out" | grep -Eq "^success [0-9]+ of 12: 95 % interval [0-9.]+-[0-9.]+ %$" || fail "interval line: $out"
[ -f "$dir/a/trials.csv" ] || fail "no trials.csv in the report"
grep -q '"success_ci95":\[' "$dir/a/result.json" || fail "result.json has no success_ci95"
[ "$(grep -c '^[0-9]' "$dir/a/trials.csv")" = 12 ] || fail "trials.csv rows: $(cat "$dir/a/trials.csv")"
"$HAKOBU" eval --suite push --world plan --trials 12 --seed 5 --report "$dir/b" >/dev/null 2>&1 || fail "run b"
"$HAKOBU" eval --suite push --world plan --trials 12 --seed 6 --report "$dir/c" >/dev/null 2>&1 || fail "run c"
out=$("$HAKOBU" eval --compare "$dir/a" "$dir/b/trials.csv") || fail "compare: exit $?"
echo "$out" | grep -q "^suite push, seed 5: 12 trials in both$" || fail "compare header: $out"
echo "$out" | grep -q "^every trial ended the same way in both runs$" || fail "the same run twice: $out"
err=$("$HAKOBU" eval --compare "$dir/a" "$dir/c" 2>&1) && fail "another seed must be refused"
echo "$err" | grep -q "not the same trials: .* is suite push seed 5, .* is suite push seed 6" || fail "seed message: $err"
"$HAKOBU" eval --compare "$dir/a" >/dev/null 2>&1; [ $? = 2 ] || fail "one run must exit 2"
err=$("$HAKOBU" eval --compare "$dir/a" "$dir/none" 2>&1) && fail "a missing run must fail"
echo "$err" | grep -q "$dir/none: cannot open" || fail "missing run message: $err"
"$HAKOBU" eval --suite push --compare "$dir/a" "$dir/b" >/dev/null 2>&1; [ $? = 2 ] || fail "--compare after other options must exit 2"
echo "ok"
