#!/bin/sh
# Normal error against time, through the harness: for height scales 16 and 256 (one sweep
# each, because the reference, exact normals, depends on the height scale), every normal method
# in both stages on 8- and 16-bit quantisations of the analytic field, on a mesh of one vertex
# per texel (513) and of a quarter of that (129), against the analytic normals in the fragment
# stage. Every row re-bakes the vertex-stage normals (rebake_every_frame in normals.json), so
# the bake's cost is in its time. Writes results/scale16.csv, results/scale256.csv and
# results/normal_error.png (plot.gp). Usage: plugins/terrain/sweep/run.sh [BUILD_DIR] [FRAMES]
set -eu
here=$(cd "$(dirname "$0")" && pwd)
build=${1:-build}
frames=${2:-5}
mkdir -p "$here/results"
for scale in 16 256; do
    out=$(mktemp -d)
    "$build/bin/atoll" sweep "$here/normals.json" -o "$out" --metric angle --frames "$frames" --no-plot \
        --set terrain.height_scale=$scale \
        --knob terrain.normal_method=ref:analytic,cross_products,central,central_clamp \
        --knob terrain.analytic_bits=8,ref:16 \
        --knob terrain.normal_stage=vertex,ref:fragment \
        --knob terrain.mesh_resolution=129,ref:513
    cp "$out/sweep.csv" "$here/results/scale$scale.csv"
    rm -rf "$out"
done
cd "$here/results" && gnuplot ../plot.gp
