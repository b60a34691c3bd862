#!/bin/sh
# Fuzzes the scene loader (parse_scene) with libFuzzer for SECONDS (default 60), building only
# the fuzz target in BUILD_DIR (default: build-fuzz) with Debian's clang. Extra arguments go to
# libFuzzer (e.g. -jobs=4). New inputs collect in BUILD_DIR/corpus, findings as
# BUILD_DIR/crash-*; docs/evaluation.md ("Fuzzing the scene loader") says how to replay one.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build-fuzz}
seconds=${1:-60}
[ $# -gt 0 ] && shift
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DATOLL_FUZZ=ON -DATOLL_BUILD_TESTS=OFF -DATOLL_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --target atoll-scene-fuzzer
mkdir -p "$build/corpus"
# libFuzzer reports every new coverage point; the log is kept, its end shown on a finding.
if ! "$build/bin/atoll-scene-fuzzer" -max_total_time="$seconds" -dict="$root/tests/fuzz/scene.dict" \
     -artifact_prefix="$build/" "$@" "$build/corpus" "$root/scenes" 2>"$build/fuzz.log"; then
  tail -n 40 "$build/fuzz.log"
  echo "fuzz-scenes: a finding; replay it with $build/bin/atoll-scene-fuzzer $build/crash-..." >&2
  exit 1
fi
tail -n 1 "$build/fuzz.log"
