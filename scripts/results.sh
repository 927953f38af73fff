#!/usr/bin/env bash
# Regenerates RESULTS.md from the benchmarks: `bash scripts/results.sh` (about 45 minutes on 2 cores).
# Every figure in RESULTS.md comes from bench_noise and bench_segmentation, run here with the settings below;
# their JSON (every run's figures) goes to bench/results/. Options:
#   --quick             a smoke run (2 runs, small budgets; minutes), written to bench/results/quick/ instead
#   --noise-args "..."  extra arguments for bench_noise (e.g. "--runs 10 --max-evals 2000000")
#   --seg-args "..."    extra arguments for bench_segmentation (e.g. "--max-evals 40000")
set -euo pipefail
cd "$(dirname "$0")/.."

quick=0
noise_extra=""
seg_extra=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --noise-args) noise_extra="$2"; shift ;;
    --seg-args) seg_extra="$2"; shift ;;
    -h|--help) sed -n '2,8p' "$0"; exit 0 ;;
    *) echo "results.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done

# The settings of the published tables. Each bench's --help explains its options.
noise_args=(--runs 5 --size 128x128 --max-evals 600000 --islands 1)
seg_args=(--runs 5 --max-evals 30000 --islands 8 --size 320x240)
out=bench/results
report=RESULTS.md
if [ "$quick" = 1 ]; then
  noise_args=(--runs 2 --size 64x64 --max-evals 20000 --islands 1)
  seg_args=(--runs 2 --max-evals 500 --islands 2 --size 160x120)
  out=bench/results/quick
  report=$out/RESULTS.md
fi
# shellcheck disable=SC2206  # the extra arguments are meant to split on spaces
noise_args+=($noise_extra)
# shellcheck disable=SC2206
seg_args+=($seg_extra)

cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j "$(nproc)" --target bench_noise bench_segmentation
rm -rf "$out/genomes"
mkdir -p "$out"

run_bench() {  # name, then the command; its Markdown to $out/name.md, its progress to the terminal
  local name=$1; shift
  echo "results.sh: $*" >&2
  local t0=$SECONDS
  "$@" --json "$out/$name.json" --save-genomes "$out/genomes" > "$out/$name.md"
  echo "$((SECONDS - t0))" > "$out/$name.seconds"
}
run_bench noise build/bench/bench_noise "${noise_args[@]}"
run_bench segmentation build/bench/bench_segmentation "${seg_args[@]}"

cpu=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
{
  echo "# Results"
  echo
  echo "Made by \`bash scripts/results.sh\` on $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!RESULTS.md' ':!bench/results' || echo ' (with uncommitted changes)')."
  echo "Machine: $(nproc) cores, ${cpu:-unknown CPU}, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo) RAM,"
  echo "$(. /etc/os-release && echo "$PRETTY_NAME"), $(c++ --version | head -1), OpenCV $(pkg-config --modversion opencv4)."
  echo "Every figure below is printed by the two commands; their JSON, with every run, is in \`$out/\`, and every"
  echo "run's best genome in \`$out/genomes/\` (\`cgpip export FILE --no-dataset\` prints one as C++)."
  echo
  echo "## Noise removal (thesis table 3.1)"
  echo
  echo "\`build/bench/bench_noise ${noise_args[*]}\` ($(cat "$out/noise.seconds") s)"
  echo
  cat "$out/noise.md"
  echo
  echo "## Segmentation (thesis table 3.2, section 3.4.4)"
  echo
  echo "\`build/bench/bench_segmentation ${seg_args[*]}\` ($(cat "$out/segmentation.seconds") s)"
  echo
  cat "$out/segmentation.md"
  if [ "$quick" = 0 ] && [ -f bench/results_discussion.md ]; then
    echo
    cat bench/results_discussion.md
  fi
} > "$report"
echo "results.sh: wrote $report and $out/"
