#!/usr/bin/env bash
# Builds cgpip and runs the whole test suite: `bash scripts/test.sh`.
# With --sanitize it builds and runs the tests under AddressSanitizer and UndefinedBehaviorSanitizer
# instead, in build-asan/. Then the fuzz harnesses run for a short, fixed time each (scripts/fuzz.sh), and
# any crash, sanitizer report, leak or timeout fails the run.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh

build=build
flags=(-DCMAKE_BUILD_TYPE=Release)
skip=()
if [ "${1:-}" = "--sanitize" ]; then
  build=build-asan
  flags=(-DCMAKE_BUILD_TYPE=Debug -DCGPIP_SANITIZE=ON -DCGPIP_BUILD_BENCH=OFF)
  export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
  export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
  # The bridge's fault sequence (cut camera, bad frames, grasp) and the free-running cameras' pairing are timed
  # against a 10 fps simulator; an -O0 sanitizer build renders under 1 frame per second (3 frames in 6 s measured
  # for the pairing test), so those two tests run in the normal build only. The learned-localiser end-to-end test
  # still runs the bridge and the simulator under the sanitizers.
  skip=(-E "bridge end to end: sim \\+ bridge|bridge pairing: the simulator's free-running cameras")
  echo "test.sh: --sanitize skips 'bridge end to end: sim + bridge, ...' and 'bridge pairing: the simulator's" \
    "free-running cameras ...' (frame-rate bound; they run in the normal build)"
fi
jobs=$(nproc)
cmake -S . -B "$build" "${flags[@]}"
cmake --build "$build" -j "$jobs"
ctest --test-dir "$build" --output-on-failure -j "$jobs" "${skip[@]}"
bash scripts/fuzz.sh --seconds "${CGPIP_FUZZ_SECONDS:-15}"
