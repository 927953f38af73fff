#!/usr/bin/env bash
# Regenerates RESULTS.md from the benchmarks: `bash scripts/results.sh` (about 7 hours on 2 cores; --only runs one part).
# Every figure in RESULTS.md comes from the benchmarks run here with the settings below (bench_noise,
# bench_segmentation, and for speed bench_evaluator, bench_scaling, bench_server_capacity and
# bench_time_to_quality);
# their JSON (every run's figures) and every run's best genome go to bench/results/. Options:
#   --only noise|covering|segmentation|ablation|inner|greedy|greedy2|greedy3|greedy4|greedy5|greedy6|greedy7|greedy8|speed|evaluator|capacity|security[,...]
#                               run these benchmarks again (noise: table 3.1 as the thesis ran it; covering:
#                               the same with training images that cover the test images' grey range;
#                               ablation: each lever of the search alone, on the validation images; inner:
#                               the same on halves of the training images, which chose the default; greedy:
#                               each other lever added to the default, on those halves (the next step);
#                               greedy2: the step after it, over the default it chose; greedy3: the
#                               parsimony price at two prices, over the default after greedy2; greedy4:
#                               mirror copies, over the same default; greedy5: a vote of 4
#                               searches sharing the budget (cgpip train --vote 4), over it; greedy6:
#                               a vote of 8 against the vote of 4 at the same budget; greedy7:
#                               the vote of 4 whose members each hold out images for selection; greedy8:
#                               the vote of 4 whose searches run on 2 of the 8 islands each; speed:
#                               the four speed benchmarks, about an hour; evaluator: the first of them
#                               alone, about 7 minutes; capacity: bench_server_capacity alone, about 4
#                               minutes; security: bench_sync and
#                               bench_cluster with and without DDS Security, about 10 minutes); the others are kept from their
#                               last run (each section of RESULTS.md names its own command, date and commit)
#   --noise-args "..."          extra arguments for bench_noise (e.g. "--runs 10 --max-evals 3000000")
#   --seg-args "..."            extra arguments for bench_segmentation (e.g. "--max-evals 100000")
#   --render                    run nothing: write RESULTS.md again from bench/results/ (after editing
#                               bench/results_discussion.md, the hand-written reading of the tables)
#   --quick                     a smoke run (2 runs, tiny budgets; about a minute) into bench/results/quick/
set -euo pipefail
cd "$(dirname "$0")/.."

quick=0
only=""
noise_extra=""
seg_extra=""
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) quick=1 ;;
    --only) only="$2"; shift ;;
    --render) only=none ;;
    --noise-args) noise_extra="$2"; shift ;;
    --seg-args) seg_extra="$2"; shift ;;
    -h|--help) sed -n '2,19p' "$0"; exit 0 ;;
    *) echo "results.sh: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
IFS=, read -r -a parts <<< "$only"
for part in "${parts[@]}"; do
  case "$part" in
    noise|covering|segmentation|ablation|inner|greedy|greedy2|greedy3|greedy4|greedy5|greedy6|greedy7|greedy8|speed|evaluator|capacity|security|none) ;;
    *) echo "results.sh: --only takes noise, covering, segmentation, ablation, inner, greedy, greedy2, greedy3, greedy4, greedy5, greedy6, greedy7, greedy8, speed, evaluator, capacity or security (or a list), not '$part'" >&2
       exit 2 ;;
  esac
done
wanted() { [ -z "$only" ] || [[ ",$only," == *",$1,"* ]]; }

# The settings of the published tables. Each bench's --help explains its options.
noise_args=(--runs 10 --size 128x128 --max-evals 1200000 --gaussian-max-evals 300000 --islands 1 --protocol thesis)
covering_args=(--runs 10 --size 128x128 --max-evals 1200000 --gaussian-max-evals 300000 --islands 1 --protocol covering)
# cgpip train's default: each run a vote of 4 searches sharing its budget (chosen by greedy5, on training halves).
seg_args=(--runs 5 --max-evals 30000 --islands 8 --size 320x240 --vote 4)
# Each lever alone over the thesis' search, and the default, side by side on the validation images ("all levers" is
# left out: nobody runs it, and it would add a quarter to the run's 80 minutes on 2 cores).
ablation_configs=(--configs thesis "+ endpoints" "+ parsimony" "+ photometric copies" "+ selection" "+ per-image fitness"
  default)
ablation_args=(--ablation --runs 3 --max-evals 30000 --islands 8 --size 320x240 "${ablation_configs[@]}")
inner_args=(--ablation --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240)
# The greedy step asks which one lever to add to the default next. "all levers" was measured in the inner
# ablation; photometric copies and selection are left out of this step to keep it within about an hour on 2
# cores (alone, over the thesis, they did no better than parsimony; selection holds out nothing of the 2
# magnetic_tile images a half has).
greedy_configs=(--configs default "default + endpoints" "default + per-image fitness")
greedy_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy_configs[@]}")
# The second greedy step, over the default that the first chose (per-image fitness added): each lever it still
# lacks, alone. It runs on the training images only, as the first did (about 75 minutes on 2 cores).
greedy2_configs=(--configs default "default + endpoints" "default + photometric copies" "default + selection")
greedy2_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy2_configs[@]}")
# The third step, over the default after the second (the endpoints added): the parsimony price, a lever that none of
# the earlier steps had, at two prices an operation.
greedy3_configs=(--prices 0.001 0.003 --configs default "default + parsimony at 0.001 an operation"
  "default + parsimony at 0.003 an operation")
greedy3_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy3_configs[@]}")
# The fourth, over the same default: mirror copies of the training images (left-right), a lever none of the earlier
# steps had.
greedy4_configs=(--configs default "default + mirror copies")
greedy4_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy4_configs[@]}")
# The fifth, over the same default: each run a vote of 4 independent searches of a quarter of the budget, the lever
# that bench_vote_of_runs measured offline on saved genomes.
greedy5_configs=(--configs default "default + vote of 4")
greedy5_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy5_configs[@]}")
# The sixth: more members at the same budget, each search an eighth of it.
greedy6_configs=(--votes 4 8 --configs "default + vote of 4" "default + vote of 8")
greedy6_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy6_configs[@]}")
# The seventh: the vote of 4 against the same vote whose members each hold out a share of the images (each its own,
# by its seed) and return the best of their bests there.
greedy7_configs=(--votes 4 --configs "default + vote of 4" "default + vote of 4 + selection")
greedy7_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy7_configs[@]}")
# The eighth: the vote of 4 against the same vote whose searches each run on 2 of the 8 islands, as they would all at
# once: the same budget in fewer, longer island runs (940 generations an island, not 235).
greedy8_configs=(--votes 4 --member-islands 2 --configs "default + vote of 4" "default + vote of 4 on 2 islands each")
greedy8_args=(--ablation --ablation-over default --inner --runs 4 --max-evals 30000 --islands 8 --size 320x240
  "${greedy8_configs[@]}")
out=bench/results
report=RESULTS.md
if [ "$quick" = 1 ]; then
  noise_args=(--runs 2 --size 64x64 --max-evals 20000 --gaussian-max-evals 20000 --islands 1 --protocol thesis)
  covering_args=(--runs 2 --size 64x64 --max-evals 20000 --gaussian-max-evals 20000 --islands 1 --protocol covering)
  seg_args=(--runs 2 --max-evals 500 --islands 2 --size 160x120 --vote 4)
  ablation_args=(--ablation --runs 1 --max-evals 300 --islands 2 --size 160x120 --only "dsb2018 stained"
    "${ablation_configs[@]}")
  inner_args=(--ablation --inner --runs 1 --max-evals 300 --islands 2 --size 160x120 --only "dsb2018 stained")
  greedy_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" "${greedy_configs[@]}")
  greedy2_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" "${greedy2_configs[@]}")
  greedy3_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" "${greedy3_configs[@]}")
  greedy4_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" "${greedy4_configs[@]}")
  greedy5_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" "${greedy5_configs[@]}")
  greedy6_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" "${greedy6_configs[@]}")
  greedy7_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" "${greedy7_configs[@]}")
  greedy8_args=(--ablation --ablation-over default --inner --runs 1 --max-evals 300 --islands 2 --size 160x120
    --only "dsb2018 stained" --votes 4 --member-islands 1 --configs "default + vote of 4"
    "default + vote of 4 on 1 island each")
  out=bench/results/quick
  report=$out/RESULTS.md
fi
# shellcheck disable=SC2206  # the extra arguments are meant to split on spaces
noise_args+=($noise_extra)
# shellcheck disable=SC2206
covering_args+=($noise_extra)
# shellcheck disable=SC2206
seg_args+=($seg_extra)

if [ "$only" != none ]; then
  cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build build -j "$(nproc)" --target bench_noise bench_segmentation bench_evaluator bench_scaling \
    bench_server_capacity bench_time_to_quality
fi
mkdir -p "$out"

commit() {
  echo "$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!RESULTS.md' ':!bench/results' || echo ' with uncommitted changes')"
}

shown() {  # the command as it can be typed again: arguments with spaces in quotes
  local a words=()
  for a in "$@"; do if [[ $a == *' '* ]]; then words+=("\"$a\""); else words+=("$a"); fi; done
  echo "${words[*]}"
}
run_bench() {  # name, then the command: its Markdown, JSON, genomes and how it was made, in $out
  local name=$1; shift
  echo "results.sh: $(shown "$@")" >&2
  rm -rf "$out/genomes/$name"
  local t0=$SECONDS made_at
  # The commit is read before the run: the tree may change while a long run goes on.
  made_at=$(commit)
  "$@" --json "$out/$name.json" --save-genomes "$out/genomes/$name" > "$out/$name.md"
  echo "\`$(shown "$@")\` ($((SECONDS - t0)) s, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $made_at)" > "$out/$name.made"
}
run_plain() {  # name, then the command: its printed table and how it was made, in $out
  local name=$1; shift
  echo "results.sh: $*" >&2
  local t0=$SECONDS made_at
  made_at=$(commit)
  { echo '```'; "$@"; echo '```'; } > "$out/$name.md"
  echo "\`$*\` ($((SECONDS - t0)) s, $(date -u '+%Y-%m-%d %H:%M UTC'), commit $made_at)" > "$out/$name.made"
}
if wanted noise; then run_bench noise build/bench/bench_noise "${noise_args[@]}"; fi
if wanted covering; then run_bench covering build/bench/bench_noise "${covering_args[@]}"; fi
if wanted segmentation; then run_bench segmentation build/bench/bench_segmentation "${seg_args[@]}"; fi
if wanted ablation; then run_bench ablation build/bench/bench_segmentation "${ablation_args[@]}"; fi
if wanted inner; then run_bench inner build/bench/bench_segmentation "${inner_args[@]}"; fi
if wanted greedy; then run_bench greedy build/bench/bench_segmentation "${greedy_args[@]}"; fi
if wanted greedy2; then run_bench greedy2 build/bench/bench_segmentation "${greedy2_args[@]}"; fi
if wanted greedy3; then run_bench greedy3 build/bench/bench_segmentation "${greedy3_args[@]}"; fi
if wanted greedy4; then run_bench greedy4 build/bench/bench_segmentation "${greedy4_args[@]}"; fi
if wanted greedy5; then run_bench greedy5 build/bench/bench_segmentation "${greedy5_args[@]}"; fi
if wanted greedy6; then run_bench greedy6 build/bench/bench_segmentation "${greedy6_args[@]}"; fi
if wanted greedy7; then run_bench greedy7 build/bench/bench_segmentation "${greedy7_args[@]}"; fi
if wanted greedy8; then run_bench greedy8 build/bench/bench_segmentation "${greedy8_args[@]}"; fi
if { wanted speed || wanted evaluator; } && [ "$quick" = 0 ]; then
  run_plain evaluator build/bench/bench_evaluator --repeats 3 --evals 5000
fi
if wanted speed && [ "$quick" = 0 ]; then
  run_plain scaling build/bench/bench_scaling
fi
if { wanted speed || wanted capacity; } && [ "$quick" = 0 ]; then
  run_plain capacity build/bench/bench_server_capacity
fi
if wanted speed && [ "$quick" = 0 ]; then
  run_plain time_to_quality build/bench/bench_time_to_quality --seconds 30 --svg "$out/time_to_quality.svg"
fi
if wanted security && [ "$quick" = 0 ]; then
  # One set of keys for the run (scripts/pki.sh); bench_sync's server and island share a process, so they use
  # the --bench principal, which may publish every topic.
  pki=$(mktemp -d)
  trap 'rm -rf "$pki"' EXIT
  bash scripts/pki.sh "$pki" --bench bench --server srv --island isl --user alice > /dev/null
  run_plain security_sync build/bench/bench_sync --security "$pki/bench" --generations 1500
  run_plain security_cluster_plain build/bench/bench_cluster --seconds 30 --repeats 2
  run_plain security_cluster build/bench/bench_cluster --seconds 30 --repeats 2 --security "$pki"
  # The temporary folder in the commands' record is of no use to a reader; name what it held instead.
  sed -i "s|$pki|PKI|g" "$out"/security_*.made "$out"/security_*.md
fi
for name in noise segmentation; do
  if [ ! -f "$out/$name.made" ]; then
    echo "results.sh: no $out/$name.md yet; run without --only first" >&2
    exit 1
  fi
done

cpu=$(lscpu | sed -n 's/^Model name:[[:space:]]*//p' | head -1)
{
  echo "# Results"
  echo
  echo "Made by \`bash scripts/results.sh\` on $(date -u '+%Y-%m-%d %H:%M UTC'), commit $(commit)."
  echo "Machine: $(nproc) cores, ${cpu:-unknown CPU}, $(awk '/MemTotal/ {printf "%.0f GiB", $2 / 1048576}' /proc/meminfo) RAM,"
  echo "$(. /etc/os-release && echo "$PRETTY_NAME"), $(c++ --version | head -1), OpenCV $(pkg-config --modversion opencv4)."
  echo "Every figure below is printed by the two commands; their JSON, with every run, is in \`$out/\`, and every"
  echo "run's best genome in \`$out/genomes/\` (\`cgpip export FILE --no-dataset\` prints one as C++)."
  echo
  echo "## Noise removal (thesis table 3.1)"
  echo
  cat "$out/noise.made"
  echo
  cat "$out/noise.md"
  echo
  if [ -f "$out/covering.made" ]; then
    cat "$out/covering.made"
    echo
    cat "$out/covering.md"
    echo
  fi
  echo "## Segmentation (thesis table 3.2, section 3.4.4)"
  echo
  cat "$out/segmentation.made"
  echo
  cat "$out/segmentation.md"
  for name in inner greedy greedy2 greedy3 greedy4 greedy5 greedy6 greedy7 greedy8 greedy8_repeat ablation; do
    [ -f "$out/$name.made" ] || continue
    echo
    case $name in
      inner) echo "## Choosing the default search (training images only)" ;;
      greedy) echo "## The next lever for the default (training images only)" ;;
      greedy2) echo "## The second step for the default (training images only)" ;;
      greedy3) echo "## A price on size, added to the default (training images only)" ;;
      greedy4) echo "## Mirror copies, added to the default (training images only)" ;;
      greedy5) echo "## A vote of four searches, added to the default (training images only)" ;;
      greedy6) echo "## A vote of eight against a vote of four (training images only)" ;;
      greedy7) echo "## A vote whose members hold out images for selection (training images only)" ;;
      greedy8) echo "## A vote whose searches run on fewer islands each (training images only)" ;;
      greedy8_repeat) echo "The same command run once more, by hand:" ;;
      ablation) echo "## Each lever of the search alone (validation images)" ;;
    esac
    echo
    cat "$out/$name.made"
    echo
    sed -n '/^Ablation:/,$p' "$out/$name.md"
  done
  if [ -f "$out/evaluator.made" ]; then
    echo
    echo "## Speed and scale"
    for name in evaluator scaling capacity time_to_quality security_sync security_cluster_plain security_cluster; do
      [ -f "$out/$name.made" ] || continue
      echo
      case $name in
        evaluator) echo "### Evaluations per second on the reference workload, before and after" ;;
        scaling) echo "### How the cost grows with images, image size and graph length" ;;
        capacity) echo "### Islands per server" ;;
        time_to_quality) echo "### Validation MCC against wall time" ;;
        security_sync)
          echo "### The cost of DDS Security"
          echo
          echo 'PKI: a folder of `scripts/pki.sh PKI --bench bench --server srv --island isl --user alice`.'
          echo "The sync, with and without it, in one run:" ;;
        security_cluster_plain) echo "The cluster as processes, without DDS Security:" ;;
        security_cluster) echo "The same, every process with DDS Security (run just after the one above):" ;;
      esac
      echo
      cat "$out/$name.made"
      echo
      cat "$out/$name.md"
      if [ "$name" = time_to_quality ] && [ -f "$out/time_to_quality.svg" ]; then
        echo
        echo "![Validation MCC of the job's best against wall time]($out/time_to_quality.svg)"
      fi
    done
  fi
  if [ "$quick" = 0 ] && [ -f bench/results_discussion.md ]; then
    echo
    cat bench/results_discussion.md
  fi
} > "$report"
echo "results.sh: wrote $report and $out/"
