#!/usr/bin/env bash
# Instructions per function of a static guest binary from the plugin's
# pcs=FILE output: each block start is charged to the symbol containing it
# (nm -n), so a block that runs into an inlined callee counts for the caller.
# Usage: tools/qemu-plugin/profile.sh BINARY PCS_FILE [NM] [TOP]
#   e.g. qemu-mipsel -plugin build/host/lib/libhakobu_insn_count.so,out=c.txt,pcs=pcs.txt prog
#        tools/qemu-plugin/profile.sh prog pcs.txt mipsel-linux-gnu-nm 25
set -euo pipefail
bin=$1 pcs=$2 nm=${3:-nm} top=${4:-30}
"$nm" -n -C "$bin" | awk '$2 ~ /^[tTwW]$/ { $2 = ""; print }' > "$pcs.syms"
python3 - "$pcs.syms" "$pcs" "$top" <<'PY'
import bisect, sys
syms = []
for line in open(sys.argv[1]):
    a, _, name = line.partition(' ')
    syms.append((int(a, 16), name.strip()))
syms.sort()
addrs = [a for a, _ in syms]
per = {}
total = 0
for line in open(sys.argv[2]):
    a, n = line.split()
    a, n = int(a, 16), int(n)
    i = bisect.bisect_right(addrs, a) - 1
    name = syms[i][1] if i >= 0 else '?'
    per[name] = per.get(name, 0) + n
    total += n
for name, n in sorted(per.items(), key=lambda kv: -kv[1])[:int(sys.argv[3])]:
    print(f"{n:14d} {100.0 * n / total:6.2f}%  {name[:110]}")
print(f"{total:14d} total")
PY
