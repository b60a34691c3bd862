#!/bin/sh
# Configures, builds and runs the whole test suite in BUILD_DIR (default: build).
# Extra arguments go to cmake's configure step, e.g. -DATOLL_SANITIZE=ON.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
cmake -S "$root" -B "$build" -G Ninja "$@"
cmake --build "$build"
ctest --test-dir "$build" --output-on-failure --timeout 600 -j"$(nproc)"
