#!/usr/bin/env bash
# Installs the Debian 12 packages hakobu needs, and only those.
# Idempotent: prints what is missing, installs it as root, or prints the
# apt-get command and fails when it is not root.  --check only reports.
set -euo pipefail

packages=(
  g++ cmake make pkg-config            # host toolchain
  googletest libgtest-dev libgmock-dev # unit tests (sources for the MIPS build)
  libeigen3-dev                        # geometry
  libopencv-dev                        # host tools and the vision benchmark only
  libmujoco-dev libosmesa6-dev         # simulator and its offscreen renderer
  g++-mipsel-linux-gnu qemu-user       # ERS-7 cross build and its tests
  mtools                               # FAT Memory Stick images
  clang libclang-rt-14-dev             # libFuzzer targets
  expect telnet                        # the console test drives the real telnet
  valgrind                             # instruction counts in make bench
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if [ ${#missing[@]} -eq 0 ]; then
  [ "${1:-}" = "--quiet" ] || echo "deps: all ${#packages[@]} packages present"
  exit 0
fi
[ "${1:-}" = "--check" ] && { echo "deps: missing: ${missing[*]}"; exit 1; }

echo "deps: installing ${missing[*]}"
cmd=(apt-get install -y -q --no-install-recommends "${missing[@]}")
if [ "$(id -u)" -ne 0 ]; then
  echo "deps: not root; run this, then try again:" >&2
  echo "  sudo apt-get update && sudo ${cmd[*]}" >&2
  exit 1
fi
export DEBIAN_FRONTEND=noninteractive
apt-get update -q >/dev/null
"${cmd[@]}"
echo "deps: done"
