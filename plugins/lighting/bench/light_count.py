#!/usr/bin/env python3
"""Frame time against point-light count: scenes/lighting.json with its point lights replaced by
N point lights on a golden-angle spiral over the island (the directional and spot lights kept),
measured by `atoll bench --sync` in one run, counts interleaved over several rounds so a load
change on a shared machine spreads over all of them. With --range R every point light reaches R
units and --modes off,on measures each count looped over (off) and clustered (on). Prints a CSV;
medians per count and mode. Beside the wall-clock frame it reports the CPU time a frame costs
(llvmpipe renders on the CPU), from the whole process's CPU time at --frames and at one frame:
on a machine shared with other work that number moves far less than wall time does.

    plugins/lighting/bench/light_count.py [--atoll build/bin/atoll] [--rounds 3] [--frames 5]
        [--range 8 --modes off,on]
"""
import argparse, json, math, os, resource, statistics, subprocess, sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__)))))


def scene_with(count, base, light_range, mode):
    scene = json.loads(json.dumps(base))
    scene["plugins"]["lighting"].setdefault("params", {})["clustering"] = mode
    points = []
    for i in range(count):
        t, a = (i + 0.5) / max(count, 1), 2.39996323 * i
        r = 30.0 * math.sqrt(t)
        points.append({"name": f"p{i}", "position": [round(r * math.cos(a), 3), 4.0, round(r * math.sin(a), 3)],
                       "color": [round(0.5 + 0.5 * math.cos(a + k * 2.094), 3) for k in range(3)],
                       "intensity": round(3.0 / math.sqrt(max(count, 1)), 4), "range": light_range})
    scene["plugins"]["lighting"]["entities"]["point_light"] = points
    return scene


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--atoll", default=os.path.join(ROOT, "build/bin/atoll"))
    ap.add_argument("--rounds", type=int, default=3)
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--counts", default="1,4,16,64,256,1000")
    ap.add_argument("--size", default="1280x720")
    ap.add_argument("--range", type=float, default=0.0, help="every point light's range (0 = unlimited)")
    ap.add_argument("--modes", default="auto", help="lighting.clustering values to measure, e.g. off,on")
    args = ap.parse_args()
    with open(os.path.join(ROOT, "scenes/lighting.json")) as f:
        base = json.load(f)
    counts = [int(c) for c in args.counts.split(",")]
    runs = [(c, m) for c in counts for m in args.modes.split(",")]
    frame, lit, cpu = {r: [] for r in runs}, {r: [] for r in runs}, {r: [] for r in runs}

    def bench(path, frames):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        out = subprocess.run([args.atoll, "bench", path, "--sync", "--json", "--frames", str(frames),
                              "--size", args.size], check=True, capture_output=True, text=True).stdout
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        return json.loads(out), (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)

    for _ in range(args.rounds):
        for run in runs:
            c, mode = run
            path = os.path.join(ROOT, "scenes", f".light_count_{c}_{mode}.json")  # beside the heightmap it names
            try:
                with open(path, "w") as f:
                    json.dump(scene_with(c, base, args.range, mode), f)
                d, cpu_many = bench(path, args.frames + 1)
                _, cpu_one = bench(path, 1)
            finally:
                os.remove(path)
            cpu[run].append(1000.0 * (cpu_many - cpu_one) / args.frames)
            frame[run].append(d["frame_ms"]["median"])
            lit[run].append(sum(p["wall_ms"]["median"] for p in d["passes"]
                                if p["name"] in ("terrain.draw", "primitives.draw", "lighting.cluster")))
            print(f"# {c} lights, clustering {mode}: frame {frame[run][-1]:.1f} ms, cpu {cpu[run][-1]:.0f} ms "
                  f"(load {os.getloadavg()[0]:.1f})", file=sys.stderr)
    print("point_lights,clustering,frame_ms_median,frame_ms_min,lit_passes_ms_median,frame_cpu_ms_median")
    for run in runs:
        print(f"{run[0]},{run[1]},{statistics.median(frame[run]):.1f},{min(frame[run]):.1f},"
              f"{statistics.median(lit[run]):.1f},{statistics.median(cpu[run]):.0f}")


if __name__ == "__main__":
    main()
