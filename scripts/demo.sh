#!/usr/bin/env bash
# Installs what is missing, builds cgpip, generates the demo scenes and trains a detector on them:
# `bash scripts/demo.sh`. Extra arguments go to `cgpip train` (they override the ones below).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target cgpip
./build/cli/cgpip demo-scenes --out runs/demo-scenes
# Four minutes of evolution on 8 islands, or less when the detector is nearly perfect (MCC >= 0.98).
./build/cli/cgpip train runs/demo-scenes --out runs/demo --islands 8 --max-evals 0 --time-limit 240 --target 0.02 "$@"
