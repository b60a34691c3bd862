#!/bin/sh
# Fuzzes the glTF loading path (load_model, then posing and skinning) with libFuzzer for SECONDS
# (default 60), building only the fuzz target in BUILD_DIR (default: build-fuzz) with Debian's
# clang, as tools/fuzz-scenes.sh does for scenes. Seeds: embedded JPEG and PNG textures (seeds/,
# written by make_seeds.py), the compressed and quantized copies of tests/data, the sample models and the malformed
# suites under tests/data/gltf, and its sparse/ and spheres/ files. Findings land as BUILD_DIR/gltf-crash-*;
# replay one with BUILD_DIR/bin/atoll-gltf-fuzzer FILE.
set -eu
root=$(cd "$(dirname "$0")/../../.." && pwd)
build=${BUILD_DIR:-$root/build-fuzz}
seconds=${1:-60}
[ $# -gt 0 ] && shift
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_CXX_COMPILER=clang++ -DCMAKE_C_COMPILER=clang \
  -DATOLL_FUZZ=ON -DATOLL_BUILD_TESTS=OFF -DATOLL_BUILD_BENCHMARKS=OFF >/dev/null
cmake --build "$build" --target atoll-gltf-fuzzer
fuzzer=$(find "$build" -name atoll-gltf-fuzzer -type f -perm -u+x | head -n 1)
mkdir -p "$build/gltf-corpus"
seeds="$root/plugins/models/fuzz/seeds $root/plugins/models/tests/data $root/scenes/models $root/tests/data/gltf/gltf-validator $root/tests/data/gltf/tinygltf $root/tests/data/gltf/gltf-samples-2 $root/tests/data/gltf/sparse $root/tests/data/gltf/spheres"
# -rss_limit_mb: a model within the fuzzer's limits must not need more.
# shellcheck disable=SC2086
# OpenImageIO's own leak on damaged images is suppressed (lsan.supp says which).
if ! LSAN_OPTIONS="suppressions=$root/plugins/models/fuzz/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}" "$fuzzer" -max_total_time="$seconds" -max_len=262144 -rss_limit_mb=2048 -artifact_prefix="$build/gltf-" \
     "$@" "$build/gltf-corpus" $seeds 2>"$build/gltf-fuzz.log"; then
  tail -n 40 "$build/gltf-fuzz.log"
  echo "fuzz-gltf: a finding; replay it with $fuzzer $build/gltf-crash-..." >&2
  exit 1
fi
tail -n 1 "$build/gltf-fuzz.log"
