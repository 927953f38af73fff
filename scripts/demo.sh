#!/usr/bin/env bash
# Installs what is missing, builds cgpip, generates the demo scenes and trains a detector on them:
# `bash scripts/demo.sh`. Extra arguments go to `cgpip train`.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target cgpip
./build/cli/cgpip demo-scenes --out runs/demo-scenes
./build/cli/cgpip train runs/demo-scenes --out runs/demo "$@"
