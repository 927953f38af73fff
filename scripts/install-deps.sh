#!/usr/bin/env bash
# Installs the Debian 12 packages cgpip builds and tests with. Safe to run again: it only installs what is missing.
set -euo pipefail
PKGS=(build-essential cmake pkg-config
      libopencv-dev libeigen3-dev
      cyclonedds-dev cyclonedds-tools
      libsqlite3-dev sqlite3
      catch2 nlohmann-json3-dev libcli11-dev
      graphviz clang-format
      clang libclang-rt-14-dev)  # libFuzzer, for scripts/fuzz.sh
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
