#!/usr/bin/env bash
# What `cmake --install` ships, used as a user would use it:
#   1. installs the build into a fresh prefix and checks the files (binary, runtime header, plugin ABI header,
#      CMake package, bash completion);
#   2. trains a small detector with the installed binary and exports it;
#   3. builds tests/packaging/consumer (find_package(cgpip), target_link_libraries(detect cgpip::runtime))
#      with the exported .hpp/.cpp only, and checks its masks against `cgpip apply`, the interpreter;
#   4. sources the installed completion and completes a few command lines.
#
# Usage: scripts/install-test.sh BUILD_DIR
set -u -o pipefail
BUILD=$(readlink -f "${1:?usage: $0 BUILD_DIR}")
HERE=$(cd "$(dirname "$0")" && pwd)
WORK=$(mktemp -d "${TMPDIR:-/tmp}/cgpip-install.XXXXXX")
trap 'rm -rf "$WORK"' EXIT
fail() { echo "FAIL: $*" >&2; exit 1; }
PREFIX="$WORK/prefix"

cmake --install "$BUILD" --prefix "$PREFIX" > "$WORK/install.log" 2>&1 || fail "cmake --install: $(tail -n 5 "$WORK/install.log")"
for f in bin/cgpip include/cgpip/cgpip_ops.hpp include/cgpip/cgpip_instances.hpp include/cgpip/plugin_abi.h \
  lib/cmake/cgpip/cgpipConfig.cmake lib/cmake/cgpip/cgpipConfigVersion.cmake lib/cmake/cgpip/cgpipTargets.cmake \
  share/bash-completion/completions/cgpip; do
  [[ -f $PREFIX/$f ]] || fail "cmake --install put no $f in the prefix"
done
echo "install: $(cd "$PREFIX" && find . -type f | sort | tr '\n' ' ')"
CGPIP="$PREFIX/bin/cgpip"

"$CGPIP" demo-scenes --out "$WORK/scenes" --train 4 --validation 3 > /dev/null || fail "installed cgpip demo-scenes"
"$CGPIP" train "$WORK/scenes" --islands 1 --max-evals 1500 --seed 3 --no-progress --out "$WORK/run" > "$WORK/train.log" 2>&1 ||
  fail "installed cgpip train: $(tail -n 5 "$WORK/train.log")"
filter=$(basename "$(ls "$WORK"/run/export/*Filter.hpp)" .hpp)
[[ -n $filter ]] || fail "the export has no *Filter.hpp"

# The consumer gets cgpip_ops.hpp from the installed package, not from the export folder.
mkdir -p "$WORK/app"
cp "$HERE"/../tests/packaging/consumer/* "$WORK/app/"
cp "$WORK/run/export/$filter.hpp" "$WORK/run/export/$filter.cpp" "$WORK/app/"
cmake -S "$WORK/app" -B "$WORK/app/build" -DCMAKE_PREFIX_PATH="$PREFIX" -DFILTER_NAME="$filter" \
  -DCMAKE_BUILD_TYPE=Release > "$WORK/consumer.log" 2>&1 || fail "configuring the consumer: $(tail -n 8 "$WORK/consumer.log")"
cmake --build "$WORK/app/build" >> "$WORK/consumer.log" 2>&1 || fail "building the consumer: $(tail -n 8 "$WORK/consumer.log")"
grep -q "$PREFIX/include/cgpip" "$WORK/app/build/CMakeFiles/detect.dir/flags.make" ||
  fail "the consumer did not take its include path from the installed package"
echo "consumer: built $filter against $PREFIX with find_package(cgpip) and cgpip::runtime"

"$CGPIP" apply "$WORK/run/export/pruned.json" "$WORK"/scenes/validation/images/*.png --out "$WORK/applied" > /dev/null 2>&1 ||
  fail "cgpip apply"
n=0
for image in "$WORK"/scenes/validation/images/*.png; do
  name=$(basename "$image")
  "$WORK/app/build/detect" "$image" "$WORK/$name" || fail "detect $name"
  cmp -s "$WORK/$name" "$WORK/applied/masks/$name" || fail "the consumer's mask of $name differs from cgpip apply's"
  n=$((n + 1))
done
echo "consumer: its masks of $n validation images are byte for byte those of cgpip apply"

# Completion: the installed script, on a few command lines.
complete_line() {  # the words of a command line, the last one being completed
  bash -c 'source "$1"; shift; COMP_WORDS=("$@"); COMP_CWORD=$(($# - 1)); _cgpip; printf "%s\n" "${COMPREPLY[@]}"' \
    _ "$PREFIX/share/bash-completion/completions/cgpip" "$@"
}
[[ $(complete_line cgpip isl) == island ]] || fail "cgpip isl<TAB> gives '$(complete_line cgpip isl)'"
complete_line cgpip island --thr | grep -x -- --threads > /dev/null || fail "cgpip island --thr<TAB> gives no --threads"
complete_line cgpip localise tr | grep -x train > /dev/null || fail "cgpip localise tr<TAB> gives no train"
complete_line cgpip train "$WORK/scenes" --max | grep -x -- --max-evals > /dev/null || fail "cgpip train DIR --max<TAB> gives no --max-evals"
complete_line cgpip server --thr | grep . > /dev/null && fail "cgpip server --thr<TAB> offers $(complete_line cgpip server --thr)"
echo "completion: island, --threads, localise train and --max-evals complete; server has no --threads"
echo "OK: the installed cgpip, its CMake package and its completion work"
