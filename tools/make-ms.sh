#!/usr/bin/env bash
# make ms: assembles the Memory Stick tree.   tools/make-ms.sh BUILD_DIR OUT_DIR
#
# Settings arrive from make's command line (exported to the environment):
#   SYSTEM=BASIC|WLAN|WCONSOLE   OPEN-R system image from the SDK (default WCONSOLE)
#   MEMPROT=memprot|nomemprot    its variant (default memprot)
#   WLAN=FILE                    network settings file (KEY=VALUE, as WLANDFLT.TXT)
#   ESSID= HOSTNAME= WEPKEY= APMODE= CHANNEL= IP= NETMASK= GATEWAY= DNS=
#                                the same on the command line (IP= means no DHCP)
#   COLTABLE=FILE.tm COLNAMES=FILE.col TARGET=FILE LANDMARKS=FILE WALKCAL=FILE
#                                hakobu's own configuration (firmware/setup/stick_setup.h):
#                                the colour table and its classes (default: the shared
#                                ERS-7 table when ../shared/data has it), the target spec
#                                (default: the built-in one), the floor landmark map, the
#                                robot's walk calibration table (all axes measured)
#   OPENRSDK_ROOT=DIR            an installed OPEN-R SDK (objects and system files)
# The tree: OUT/OPEN-R/MW/CONF/{OBJECT,CONNECT}.CFG (MS/, the files the host
# runtime reads too), OUT/OPEN-R/MW/OBJS/*.BIN (SDK builds only),
# OUT/OPEN-R/MW/DATA/ (hakobu's configuration, 8.3 names),
# OUT/OPEN-R/SYSTEM/ (SDK system files; CONF/WLANDFLT.TXT from the settings).
# Ends with `hakobu ms check OUT`.
set -euo pipefail
BUILD=${1:?usage: make-ms.sh BUILD_DIR OUT_DIR}
OUT=${2:?usage: make-ms.sh BUILD_DIR OUT_DIR}
ROOT=$(cd "$(dirname "$0")/.." && pwd)
HAKOBU=$BUILD/bin/hakobu
SYSTEM=${SYSTEM:-WCONSOLE}
MEMPROT=${MEMPROT:-memprot}
say() { echo "make ms: $*"; }
die() { echo "make ms: error: $*" >&2; exit 1; }

[ -x "$HAKOBU" ] || die "$HAKOBU is missing (make host builds it)"
case "$SYSTEM" in BASIC|WLAN|WCONSOLE) ;; *) die "SYSTEM=$SYSTEM: choose BASIC, WLAN or WCONSOLE" ;; esac
case "$MEMPROT" in memprot|nomemprot) ;; *) die "MEMPROT=$MEMPROT: choose memprot or nomemprot" ;; esac

rm -rf "$OUT"
mkdir -p "$OUT"
cp -R "$ROOT/MS/." "$OUT/"
mkdir -p "$OUT/OPEN-R/MW/OBJS" "$OUT/OPEN-R/MW/DATA" "$OUT/OPEN-R/SYSTEM/CONF"

# Objects and system files: only with an installed OPEN-R SDK.
if [ -n "${OPENRSDK_ROOT:-}" ] && [ -d "$OPENRSDK_ROOT/OPEN_R/include" ]; then
  sysdir=$OPENRSDK_ROOT/OPEN_R/MS_ERS7/$SYSTEM/$MEMPROT/OPEN-R
  [ -d "$sysdir" ] || die "$sysdir is missing: SYSTEM=$SYSTEM MEMPROT=$MEMPROT is not in this SDK"
  cp -R "$sysdir/SYSTEM/." "$OUT/OPEN-R/SYSTEM/"
  [ -d "$sysdir/MW" ] && cp -Rn "$sysdir/MW/." "$OUT/OPEN-R/MW/" 2>/dev/null || true
  bins=$(find "$BUILD/openr" -maxdepth 1 -name '*.BIN' 2>/dev/null | sort || true)
  [ -n "$bins" ] || die "no .BIN files in $BUILD/openr: configure $BUILD with OPENRSDK_ROOT set and build target hakobu_openr_bins"
  for b in $bins; do cp "$b" "$OUT/OPEN-R/MW/OBJS/"; done
  say "objects: $(echo $bins | wc -w) .BIN files; system: $SYSTEM/$MEMPROT from $OPENRSDK_ROOT"
else
  say "OPENRSDK_ROOT is not set (or holds no OPEN-R SDK): the tree gets no .BIN files and no"
  say "  OPEN-R system files (they cannot be built here); everything else is assembled and checked,"
  say "  and 'hakobu ms flash' keeps the stick's own system files"
fi

# Network settings.
wlan_args=()
[ -n "${ESSID:-}" ] && wlan_args+=("ESSID=$ESSID")
[ -n "${HOSTNAME_AIBO:-${AIBO_HOSTNAME:-}}" ] && wlan_args+=("HOSTNAME=${HOSTNAME_AIBO:-$AIBO_HOSTNAME}")
# HOSTNAME from make's command line only (the shell's own $HOSTNAME is the PC's).
if [ -n "${MAKEFLAGS:-}" ] && printf '%s' "$MAKEFLAGS" | grep -qE '(^| )HOSTNAME='; then
  wlan_args+=("HOSTNAME=$HOSTNAME")
fi
[ -n "${WEPKEY:-}" ] && wlan_args+=("WEPENABLE=1" "WEPKEY=$WEPKEY")
[ -n "${APMODE:-}" ] && wlan_args+=("APMODE=$APMODE")
[ -n "${CHANNEL:-}" ] && wlan_args+=("CHANNEL=$CHANNEL")
if [ -n "${IP:-}" ]; then
  wlan_args+=("USE_DHCP=0" "ETHER_IP=$IP" "ETHER_NETMASK=${NETMASK:-255.255.255.0}" "IP_GATEWAY=${GATEWAY:-$IP}")
fi
[ -n "${DNS:-}" ] && wlan_args+=("DNS_SERVER_1=$DNS")
wlan_out=$OUT/OPEN-R/SYSTEM/CONF/WLANDFLT.TXT
if [ -n "${WLAN:-}" ]; then
  [ -f "$WLAN" ] || die "WLAN=$WLAN: no such file"
  "$HAKOBU" ms wlan --from "$WLAN" --out "$wlan_out" ${wlan_args[@]+"${wlan_args[@]}"} || die "bad network settings"
  say "network: $wlan_out from $WLAN"
elif [ ${#wlan_args[@]} -gt 0 ]; then
  [ -n "${ESSID:-}" ] || die "network settings need ESSID=..."
  [ -z "${IP:-}" ] && wlan_args+=("USE_DHCP=1")
  [ -z "${APMODE:-}" ] && wlan_args+=("APMODE=1")
  "$HAKOBU" ms wlan --out "$wlan_out" "${wlan_args[@]}" || die "bad network settings"
  say "network: $wlan_out (${wlan_args[*]})"
else
  say "no network settings (make ms ESSID=... [IP=...] or WLAN=FILE): the stick keeps its WLANDFLT.TXT"
fi

# hakobu's configuration, under fixed 8.3 names in OPEN-R/MW/DATA.
copy_conf() {   # VAR NAME83 what
  local src=${!1:-}
  [ -n "$src" ] || return 0
  [ -f "$src" ] || die "$1=$src: no such file"
  cp "$src" "$OUT/OPEN-R/MW/DATA/$2"
  say "$3: $src -> OPEN-R/MW/DATA/$2"
}
shared_data=$ROOT/../shared/data/ers7
if [ -z "${COLTABLE:-}" ] && [ -z "${COLNAMES:-}" ] && [ -f "$shared_data/7general.tm" ] && [ -f "$shared_data/default.col" ]; then
  COLTABLE=$shared_data/7general.tm COLNAMES=$shared_data/default.col
fi
[ -n "${COLTABLE:-}" ] && [ -z "${COLNAMES:-}" ] && die "COLTABLE=$COLTABLE needs its class list: COLNAMES=FILE.col"
[ -n "${COLNAMES:-}" ] && [ -z "${COLTABLE:-}" ] && die "COLNAMES=$COLNAMES needs its table: COLTABLE=FILE.tm"
copy_conf COLTABLE COLOR.TM "colour table"
copy_conf COLNAMES COLOR.COL "colour classes"
copy_conf TARGET TARGET.CFG "target specification"
copy_conf LANDMARKS LANDMARK.CFG "floor landmarks"
copy_conf WALKCAL WALKCAL.TXT "walk calibration"
rmdir "$OUT/OPEN-R/MW/DATA" 2>/dev/null || true
rmdir "$OUT/OPEN-R/MW/OBJS" 2>/dev/null || true
rmdir "$OUT/OPEN-R/SYSTEM/CONF" "$OUT/OPEN-R/SYSTEM" 2>/dev/null || true

say "checking $OUT"
"$HAKOBU" ms check "$OUT"
