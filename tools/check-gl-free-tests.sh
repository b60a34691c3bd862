#!/bin/sh
# The GL-free test tier (CTest label `unit`) must run where no GL driver is. None of its
# executables may need libEGL, libGL, libOpenGL, libGLX, libGLdispatch or GLFW (which loads GL),
# directly or through another library (ldd lists both); and none may contain an EGL symbol (the
# host's EGL loader, glad's gladLoadEGL, opens libEGL with dlopen, which ldd cannot see). The
# executables are the ones CTest runs under the label, so a new one is checked without being
# named here.
# Usage: tools/check-gl-free-tests.sh [BUILD_DIR]  (default: build)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-${BUILD_DIR:-$root/build}}
executables=$(ctest --test-dir "$build" -L '^unit$' --show-only=json-v1 | python3 -c '
import json, sys
seen = set()
for test in json.load(sys.stdin)["tests"]:
    command = test.get("command") or []
    if command and command[0] not in seen:
        seen.add(command[0])
        print(command[0])')
if [ -z "$executables" ]; then
    echo "check-gl-free-tests: CTest in $build lists no test labelled unit (is it configured and built?)" >&2
    exit 1
fi
status=0
count=0
for exe in $executables; do
    count=$((count + 1))
    if [ ! -x "$exe" ]; then
        echo "check-gl-free-tests: $exe is not built (cmake --build $build)" >&2
        status=1
        continue
    fi
    found=$(ldd "$exe" | grep -E '^[[:space:]]*lib(EGL|GL|OpenGL|GLX|GLdispatch|glfw)[.-]' || true)
    symbols=$(nm -C "$exe" | grep -E ' (glad[A-Za-z]*EGL[A-Za-z]*|egl[A-Z][A-Za-z]*)$' | head -3 || true)
    if [ -n "$found" ] || [ -n "$symbols" ]; then
        echo "check-gl-free-tests: $exe is a GL-free test but needs GL or EGL:" >&2
        [ -z "$found" ] || echo "$found" >&2
        [ -z "$symbols" ] || echo "$symbols" >&2
        echo "  keep GL out of its sources (cmake/AtollPluginTests.cmake, atoll_add_unit_tests), or name it *GLTest" >&2
        status=1
    else
        echo "ok: $(basename "$exe") needs no GL or EGL library and has no EGL symbol"
    fi
done
[ "$status" -eq 0 ] && echo "check-gl-free-tests: $count GL-free test executables, none needs GL or EGL"
exit "$status"
