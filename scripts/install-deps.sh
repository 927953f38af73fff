#!/usr/bin/env bash
# Installs the Debian 12 packages cgpip builds and tests with: scripts/deps/build.txt and scripts/deps/test.txt.
# Safe to run again: it only installs what is missing.
set -euo pipefail
deps="$(dirname "$0")/deps"
mapfile -t PKGS < <(sed 's/#.*//' "$deps/build.txt" "$deps/test.txt" | tr -s ' \t' '\n' | grep -v '^$')
missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "cgpip: installing ${missing[*]}"
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi
