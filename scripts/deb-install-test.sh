#!/usr/bin/env bash
# The .deb on a fresh Debian 12: `apt install ./cgpip_*.deb` in a minimal Debian 12 root made by debootstrap
# (or given), inside a chroot, then the installed cgpip trains and exports a small detector there.
#
# Usage: scripts/deb-install-test.sh (path/to/cgpip_VERSION_ARCH.deb | BUILD_DIR) [ROOTFS]
# Given a build folder, it first packs the .deb there with cpack. Needs root, the Debian mirror, and
# debootstrap when no ROOTFS is given (a copy is used: ROOTFS itself is left as it was). Exits 77 (skipped,
# saying why) without root, debootstrap or the mirror.
set -u -o pipefail
ARG=$(readlink -f "${1:?usage: $0 (path/to/cgpip_*.deb | BUILD_DIR) [ROOTFS]}")
BASE=${2:-}
fail() { echo "FAIL: $*" >&2; exit 1; }
skip() { echo "SKIP: $*"; exit 77; }
[[ $(id -u) == 0 ]] || skip "not root (the test installs into a chroot)"
[[ -n $BASE ]] || command -v debootstrap > /dev/null || skip "no debootstrap (scripts/install-deps.sh installs it)"
WORK=$(mktemp -d "${TMPDIR:-/tmp}/cgpip-deb.XXXXXX")
DEB=$ARG
if [[ -d $ARG ]]; then
  cpack -G DEB --config "$ARG/CPackConfig.cmake" -B "$WORK/pkg" > "$WORK/cpack.log" 2>&1 ||
    fail "cpack: $(tail -n 5 "$WORK/cpack.log")"
  DEB=$(ls "$WORK"/pkg/cgpip_*.deb)
  echo "cpack: $(basename "$DEB"), Depends: $(dpkg-deb -f "$DEB" Depends)"
fi
ROOT="$WORK/root"
cleanup() {
  umount "$ROOT/proc" "$ROOT/dev" 2> /dev/null
  rm -rf "$WORK"
}
trap cleanup EXIT
mkdir -p "$WORK"
if [[ -n $BASE ]]; then
  cp -a "$BASE" "$ROOT" || fail "cannot copy $BASE"
else
  debootstrap --variant=minbase bookworm "$ROOT" http://deb.debian.org/debian > "$WORK/debootstrap.log" 2>&1 ||
    skip "debootstrap could not make a Debian 12 root (is the mirror reachable?): $(tail -n 1 "$WORK/debootstrap.log")"
fi
mount -t proc proc "$ROOT/proc"
mount --bind /dev "$ROOT/dev"
cp /etc/resolv.conf "$ROOT/etc/resolv.conf"
cp "$DEB" "$ROOT/tmp/"
in_root() { chroot "$ROOT" env -i PATH=/usr/sbin:/usr/bin:/sbin:/bin HOME=/root DEBIAN_FRONTEND=noninteractive "$@"; }
echo "fresh root: $(in_root cat /etc/debian_version), cgpip installed before: $(in_root sh -c 'command -v cgpip || echo no')"
in_root apt-get update -qq > "$WORK/apt.log" 2>&1 || skip "apt-get update in the root failed: $(tail -n 1 "$WORK/apt.log")"
in_root apt-get install -y -qq --no-install-recommends "/tmp/$(basename "$DEB")" >> "$WORK/apt.log" 2>&1 ||
  fail "apt install ./$(basename "$DEB"): $(tail -n 5 "$WORK/apt.log")"
echo "apt install ./$(basename "$DEB"): $(grep -c '^Setting up' "$WORK/apt.log") packages set up, $(in_root cgpip --version)"
in_root cgpip demo-scenes --out /tmp/scenes --train 4 --validation 2 > /dev/null || fail "cgpip demo-scenes in the root"
in_root cgpip train /tmp/scenes --islands 1 --max-evals 500 --no-progress --out /tmp/run > "$WORK/train.log" 2>&1 ||
  fail "cgpip train in the root: $(tail -n 5 "$WORK/train.log")"
[[ -f $ROOT/tmp/run/export/ScenesFilter.cpp ]] || fail "no export in the root"
echo "OK: on a fresh Debian 12, apt installed the .deb with its dependencies, and cgpip trained and exported there"
