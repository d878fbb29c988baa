#!/usr/bin/env bash
# Type-checks hal/openr with the ERS-7 cross compiler against the test-only
# SDK stand-ins in shim/ (no OPEN-R SDK is installed here):
#   syntax_check.sh SOURCE_DIR CXX WORK_DIR
# def.h / entry.h, which stubgen2 makes from each stub.cfg, are made here
# from the same stub.cfg files (counts and the Console's Extra entries).
set -euo pipefail
SRC=$1 CXX=$2 WORK=$3
SHIM=$SRC/host-tests/openr/shim
rm -rf "$WORK" && mkdir -p "$WORK"
flags=(-std=c++17 -fsyntax-only -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Werror
       -march=rm7000 -mabi=32 -I"$SHIM" -I"$SHIM/MCOOP" -I"$SRC" -isystem /usr/include/eigen3)
status=0
for pair in Vision:vision Cognition:cognition Locomotion:locomotion Console:console; do
  obj=${pair%%:*} dir=${pair#*:}
  stub=$SRC/firmware/$dir/stub.cfg
  gen=$WORK/$obj
  mkdir -p "$gen"
  ns=$(sed -n 's/^NumOfOSubject *: *\([0-9]*\).*/\1/p' "$stub")
  no=$(sed -n 's/^NumOfOObserver *: *\([0-9]*\).*/\1/p' "$stub")
  printf 'const int numOfSubject = %s;\nconst int numOfObserver = %s;\n' "$ns" "$no" > "$gen/def.h"
  if [ -f "$SRC/hal/openr/$obj.extra" ]; then
    {
      echo "enum {"
      sed -n 's/^Extra *: *\([A-Za-z_]*\)().*/  entry\1,/p' "$SRC/hal/openr/$obj.extra"
      echo "  numOfExtraEntry };"
      echo "static Selector Extra_Entry[numOfExtraEntry];"
    } > "$gen/entry.h"
  fi
  # Every handler stub.cfg names must be a member of the OPEN-R class.
  for fn in $(sed -n 's/^Service *:.*, *\([A-Za-z_][A-Za-z0-9_]*\)() *$/\1/p' "$stub"); do
    grep -q "void $fn(" "$SRC/hal/openr/$obj.cc" || { echo "hal/openr/$obj.cc: no $fn() for $stub" >&2; status=1; }
  done
  echo "syntax: hal/openr/$obj.cc"
  "$CXX" "${flags[@]}" -I"$gen" "$SRC/hal/openr/$obj.cc" || status=1
done
for f in port_bridge.cpp ant_console.cpp; do
  echo "syntax: hal/openr/$f"
  "$CXX" "${flags[@]}" "$SRC/hal/openr/$f" || status=1
done
exit $status
