#!/bin/sh
# Atoll against the OGRE 1.12 peer (../shared/peers/ogre-island) on the same machine, back to
# back: for each round and each configuration, the peer's run (its own process, under Xvfb),
# then Atoll's `atoll bench --sync` on the matching scene, with and without Atoll's terrain level
# of detail. Prints every run, then per
# configuration the median of the rounds' medians and the ratio Atoll / OGRE.
#   benchmarks/ogre-side-by-side.sh [FRAMES] [WARMUP] [ROUNDS]    (defaults 100 10 3)
# ONLY="terrain_lod full" limits the run to those configurations (default: all).
# PEER_HEAP=atoll runs the peer with the heap settings Atoll's programs make for themselves
# (core/util/heap.hpp), as glibc tunables, to see whether they are what makes the difference.
# Needs the peer's packages (apt-get install -y libogre-1.12-dev xvfb) and a built Atoll in
# $BUILD_DIR (default build/; built here when missing). A benchmark, not a test: not in ctest.
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build}
peer=${OGRE_PEER:-$root/../shared/peers/ogre-island}
peer_env=
if [ "${PEER_HEAP:-}" = atoll ]; then
  peer_env="GLIBC_TUNABLES=glibc.malloc.mmap_threshold=33554432:glibc.malloc.trim_threshold=1073741824"
elif [ -n "${PEER_HEAP:-}" ]; then
  echo "PEER_HEAP='$PEER_HEAP': the only value is atoll" >&2; exit 1
fi
frames=${1:-100}
warmup=${2:-10}
rounds=${3:-3}
terrain_scene=$root/benchmarks/ogre/island_terrain.json
island=$root/scenes/island.json

[ -x "$peer/run.sh" ] || { echo "no OGRE peer at $peer (set OGRE_PEER)" >&2; exit 1; }
command -v xvfb-run >/dev/null || { echo "xvfb-run missing: apt-get install -y xvfb" >&2; exit 1; }
[ -f /usr/include/OGRE/Ogre.h ] || { echo "OGRE 1.12 missing: apt-get install -y libogre-1.12-dev" >&2; exit 1; }
if [ ! -x "$build/bin/atoll" ]; then
  cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release >/dev/null
  cmake --build "$build" --target atoll >/dev/null
fi

# config | the peer's config | Atoll's scene | Atoll's changes to it. The peer draws its full
# grid; each terrain configuration runs with Atoll's terrain level of detail (the tessellation
# plugin, "lod") and with the full grid like the peer's (--disable tessellation). The peer's
# `full` (terrain, water, three prefab models, both maps re-rendered, no post-processing) is
# set against Atoll's island as written (more: Gerstner water to the horizon, glTF models with
# a skinned Fox, haze, depth of field, tone mapping), without its depth of field, and at its
# low preset. Like the peer's, these run animated (scene time advancing 0.04 s a frame: the
# water moves, the Fox walks, both shadow maps are rendered again) with the camera standing
# still at its first pose (--hold-camera), not along the island's fly-through.
full="--disable tessellation"
unshadowed="--set lighting.directional_light[sun].shadows=false --set lighting.directional_light[fill].shadows=false"
animated="--time-step 0.04 --hold-camera"
moving="--add primitives.sphere[bob] --set primitives.sphere[bob].position=0,60,0 --set primitives.sphere[bob].radius=4 --set primitives.sphere[bob].bob=5 --time-step 0.04"
configs="terrain|terrain|$terrain_scene|$full $unshadowed
terrain_lod|terrain|$terrain_scene|$unshadowed
terrainshadow|terrainshadow|$terrain_scene|$full
terrainshadow_lod|terrainshadow|$terrain_scene|
terrainshadow_moving|terrainshadow|$terrain_scene|$full $moving
terrainshadow_moving_lod|terrainshadow|$terrain_scene|$moving
terrainshadow_moving_caster2|terrainshadow|$terrain_scene|$full $moving --set terrain.shadow_caster_step=2
full|full|$island|$animated
full_no_dof|full|$island|$animated --disable dof
full_low|full|$island|$animated --preset low"
if [ -n "${ONLY:-}" ]; then
  configs=$(echo "$configs" | while IFS='|' read -r name rest; do
    case " $ONLY " in *" $name "*) echo "$name|$rest" ;; esac
  done)
  [ -n "$configs" ] || { echo "ONLY='$ONLY' names no configuration" >&2; exit 1; }
fi

out=$(mktemp)
trap 'rm -f "$out"' EXIT
echo "round config ogre_median_ms atoll_median_ms load_before"
for round in $(seq "$rounds"); do
  echo "$configs" | while IFS='|' read -r name ogre scene extra; do
    load=$(cut -d' ' -f1 /proc/loadavg)
    # shellcheck disable=SC2086 # $peer_env is empty or one assignment
    o=$(env $peer_env CONFIGS=$ogre "$peer/run.sh" "$frames" "$warmup" | sed -n 's/.*median_ms=\([0-9.]*\).*/\1/p')
    # shellcheck disable=SC2086 # $extra is a list of arguments
    a=$("$build/bin/atoll" bench "$scene" --frames "$frames" --sync --json $extra |
        python3 -c 'import json, sys; print(round(json.load(sys.stdin)["frame_ms"]["median"], 2))')
    echo "$round $name $o $a $load" | tee -a "$out"
  done
done
echo
echo "config                         OGRE ms   Atoll ms   Atoll/OGRE   (medians of $rounds rounds of $frames frames)"
python3 - "$out" <<'PY'
import statistics, sys
runs = {}
for line in open(sys.argv[1]):
    _, name, o, a, _ = line.split()
    runs.setdefault(name, []).append((float(o), float(a)))
for name, rs in runs.items():
    o = statistics.median(r[0] for r in rs)
    a = statistics.median(r[1] for r in rs)
    per_round = ", ".join(f"{r[1] / r[0]:.2f}" for r in rs)
    print(f"{name:30s} {o:8.1f} {a:10.1f} {a / o:12.2f}   (per round: {per_round})")
PY
