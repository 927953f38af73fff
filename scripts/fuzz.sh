#!/usr/bin/env bash
# Builds the libFuzzer harnesses of fuzz/ with clang, ASan and UBSan (in build-fuzz/), writes their seed
# corpora (real cluster messages and detectors from fuzz_seeds, the YARP captures of tests/data), and runs
# each harness for a fixed time. Fails on any crash, sanitizer report, leak or timeout.
#   bash scripts/fuzz.sh [--seconds N]   (default 20 s per harness; CI runs it from scripts/test.sh)
# The corpora grow in build-fuzz/corpus/<harness>/; a finding is saved as build-fuzz/crash-* and the log
# names the harness. Replay one with: build-fuzz/fuzz/<harness> build-fuzz/crash-...
set -euo pipefail
cd "$(dirname "$0")/.."
seconds=20
while [ $# -gt 0 ]; do
  case "$1" in
    --seconds) seconds=$2; shift 2 ;;
    -h|--help) sed -n '2,7p' "$0"; exit 0 ;;
    *) echo "fuzz.sh: unknown option $1 (see --help)" >&2; exit 2 ;;
  esac
done
if ! command -v clang++ >/dev/null 2>&1; then
  echo "fuzz.sh: skipped: clang++ is not installed (scripts/install-deps.sh installs clang)"
  exit 0
fi
build=build-fuzz
sanitize="-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer"
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_C_COMPILER=clang -DCMAKE_CXX_COMPILER=clang++ \
  -DCGPIP_FUZZ=ON -DCGPIP_BUILD_TESTS=OFF -DCGPIP_BUILD_BENCH=OFF \
  -DCMAKE_C_FLAGS="$sanitize -fsanitize=fuzzer-no-link" -DCMAKE_CXX_FLAGS="$sanitize -fsanitize=fuzzer-no-link" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
harnesses=(fuzz_cluster_messages fuzz_genome fuzz_yarp_decoders fuzz_yarp_port fuzz_yarp_names fuzz_image_header)
cmake --build "$build" -j "$(nproc)" --target "${harnesses[@]}" fuzz_seeds

seeds=$build/seeds
rm -rf "$seeds"
"$build/fuzz/fuzz_seeds" "$seeds"
# The YARP captures as they came over the wire: what peers send to a port, to the name server, and what
# the decoders read (with the decoder's selector byte in front for fuzz_yarp_decoders).
mkdir -p "$seeds/yarp_port" "$seeds/yarp_names" "$seeds/yarp_decoders"
for f in tests/data/yarp-*/admin/*.c2s.bin tests/data/yarp-*/data/*.c2s.bin; do
  name=$(echo "$f" | tr '/' '_')
  head -c 65536 "$f" > "$seeds/yarp_port/$name"
  for selector in 4 5; do
    { printf "\\x0$selector"; head -c 65536 "$f"; } > "$seeds/yarp_decoders/${selector}_$name"
  done
done
for f in tests/data/yarp-*/*/*.s2c.bin; do
  name=$(echo "$f" | tr '/' '_')
  for selector in 0 1 3; do { printf "\\x0$selector"; head -c 65536 "$f"; } > "$seeds/yarp_decoders/${selector}_$name"; done
done
for f in tests/data/yarp-*/nameserver/*.c2s.bin; do
  name=$(echo "$f" | tr '/' '_')
  { printf '\x00'; cat "$f"; } > "$seeds/yarp_names/$name"
done
for f in tests/data/yarp-*/nameserver/*.s2c.bin; do
  name=$(echo "$f" | tr '/' '_')
  { printf '\x02'; cat "$f"; } > "$seeds/yarp_names/$name"
done
printf '\x01/tmp 127.0.0.1 10000 yarp\n' > "$seeds/yarp_names/yarp_conf"

export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
failed=()
for h in "${harnesses[@]}"; do
  corpus=$build/corpus/$h
  mkdir -p "$corpus"
  seed_dir=$seeds/${h#fuzz_}
  log=$build/$h.log
  echo "fuzz.sh: $h for $seconds s (seeds: $seed_dir)"
  if "$build/fuzz/$h" "$corpus" "$seed_dir" -max_total_time="$seconds" -timeout=20 -rss_limit_mb=4096 \
      -max_len=65536 -artifact_prefix="$build/$h-" -print_final_stats=1 > "$log" 2>&1; then
    grep -E "^stat::number_of_executed_units|^stat::new_units_added" "$log" | tr '\n' ' ' | sed "s/^/fuzz.sh: $h: /"
    echo
  else
    echo "fuzz.sh: $h FAILED; the end of $log:" >&2
    tail -40 "$log" >&2
    failed+=("$h")
  fi
done
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz.sh: findings in ${failed[*]} (inputs saved as $build/<harness>-crash-*)" >&2
  exit 1
fi
echo "fuzz.sh: no finding in ${#harnesses[@]} harnesses"
