#!/bin/sh
# Per-frame CPU overhead of the host with the empty-pass chains loaded as modules and linked
# in (ATOLL_STATIC_PLUGINS=ON): builds atoll-host-benchmark in two trees, runs
# BM_FramePluginChain in each, prints each median and the static/dynamic ratio. The static
# build also still loads the test plugins' identical chains as modules (BM_FrameEmptyPasses),
# which gives the ratio within one binary, free of differences between two builds' layouts.
#   benchmarks/static-vs-dynamic.sh [DYNAMIC_BUILD_DIR] [STATIC_BUILD_DIR]   (default build, build-static)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
dynamic=${1:-$root/build}
static=${2:-$root/build-static}
jobs=${JOBS:-2}
reps=${REPS:-5}
for pair in "$dynamic OFF" "$static ON"; do
  set -- $pair
  cmake -S "$root" -B "$1" -G Ninja -DATOLL_STATIC_PLUGINS="$2" -DATOLL_BUILD_BENCHMARKS=ON >/dev/null
  cmake --build "$1" --target atoll-host-benchmark -j "$jobs" >/dev/null
  "$1/bin/atoll-host-benchmark" --benchmark_filter='BM_FramePluginChain|BM_FrameEmptyPasses/' --benchmark_repetitions="$reps" \
    --benchmark_report_aggregates_only=true --benchmark_format=json >"$1/static-vs-dynamic.json"
done
python3 - "$dynamic/static-vs-dynamic.json" "$static/static-vs-dynamic.json" <<'PY'
import json, sys
def medians(path):
    runs = json.load(open(path))["benchmarks"]
    return {r["name"]: (r["real_time"], r.get("label", "")) for r in runs if r.get("aggregate_name") == "median"}
d, s = medians(sys.argv[1]), medians(sys.argv[2])
print(f"{'passes':>6} {'dynamic build us':>17} {'static build us':>16} {'ratio':>6}   "
      f"{'static build, module us':>24} {'ratio':>6}")
for n in ("1", "10", "100"):
    (dt, dl), (st, sl) = d[f"BM_FramePluginChain/{n}_median"], s[f"BM_FramePluginChain/{n}_median"]
    mt, ml = s[f"BM_FrameEmptyPasses/{n}_median"]
    if (dl, sl, ml) != ("dynamic", "static", "dynamic"):
        sys.exit(f"{n} passes: labels {dl}/{sl}/{ml}: the static build did not link the plugin in")
    print(f"{n:>6} {dt:17.2f} {st:16.2f} {st / dt:6.3f}   {mt:24.2f} {st / mt:6.3f}")
PY
