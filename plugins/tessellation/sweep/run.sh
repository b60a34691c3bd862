#!/bin/sh
# The README's table: primitives and image error from TessellationMeasureGLTest, frame times
# from `atoll bench --sync` (median of --frames after a warm-up), on sweep/ground.json.
# Usage: plugins/tessellation/sweep/run.sh BUILD_DIR  (prints CSV on stdout)
# The surface to the horizon: ATOLL_TESS_MEASURE_SET="tessellation.quad_size=640;
# tessellation.quad_patches=32;tessellation.bump_waves=48" for the error rows, and the same
# --set for bench (BENCH_SET="--set tessellation.quad_size=640 ...").
set -eu
build=${1:-build}
here=$(dirname "$0")
ATOLL_TESS_MEASURE=1 "$build/bin/atoll-tessellation-tests" --gtest_filter='TessellationMeasureGLTest.*' | grep '^metric=\|^setting'
echo "setting,frame_ms_median,tessellation_draw_ms_median"
bench() {
    name=$1; shift
    # shellcheck disable=SC2086
    "$build/bin/atoll" bench "$here/ground.json" --sync --frames 5 --json ${BENCH_SET:-} "$@" 2>/dev/null |
        python3 -c "
import json, sys
d = json.load(sys.stdin)
draw = [p['wall_ms']['median'] for p in d['passes'] if p['name'] == 'tessellation.draw'][0]
print('%s,%.1f,%.1f' % (sys.argv[1], d['frame_ms']['median'], draw))" "$name"
}
for level in 1 2 4 8 16 32 64; do bench "uniform $level" --set tessellation.metric=uniform --set tessellation.max_level=$level; done
for far in 20 40 80 160 320; do bench "distance far $far" --set tessellation.metric=distance --set tessellation.far=$far; done
for t in 0.5 1 2 4 8 16 32; do bench "screen $t" --set tessellation.metric=screen --set tessellation.target_pixels=$t; done
for t in 0.05 0.1 0.2 0.4 0.8 1.6; do bench "deviation $t" --set tessellation.metric=deviation --set tessellation.target_pixels=$t; done
