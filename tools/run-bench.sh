#!/usr/bin/env bash
# make bench: runs every tools/bench/*.sh section in name order.  Each
# section gets the host and MIPS build directories, prints its own table and
# writes build/bench/<section>.json.  A failing section is reported and the
# others still run; the exit status says whether any failed.
set -uo pipefail
BUILD=${1:-build/host} MIPS=${2:-build/mipsel}
mkdir -p build/bench
status=0
for section in tools/bench/*.sh; do
  [ -e "$section" ] || continue
  name=$(basename "$section" .sh)
  echo
  echo "=== bench: $name"
  if ! bash "$section" "$BUILD" "$MIPS"; then
    echo "bench: $name FAILED"
    status=1
  fi
done
echo
ls build/bench/*.json 2>/dev/null | sed 's/^/wrote /'
exit $status
