#!/usr/bin/env bash
# Formats every C and C++ source of the repository with its .clang-format: `bash scripts/format.sh`.
# With --check it changes nothing and exits non-zero, naming the files, when one is not formatted.
set -euo pipefail
cd "$(dirname "$0")/.."
mapfile -t files < <(git ls-files '*.cpp' '*.hpp' '*.h' | grep -v '^tests/data/')
if [ "${1:-}" = "--check" ]; then
  clang-format --dry-run -Werror "${files[@]}"
else
  clang-format -i "${files[@]}"
fi
