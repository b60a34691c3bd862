#!/usr/bin/env python3
"""Cost curves of the island: frame time and first-frame time against the heightmap's size, the
output resolution and the number of model instances, as CSV and gnuplot plots.

    benchmarks/cost_curves.py [--build build] [--out DIR] [--rounds 2] [--frames 5]
        [--heightmaps 513,1025,2049,4097,8193] [--sizes 640x360,1280x720,1920x1080,2560x1440,3840x2160]
        [--instances 1,10,100,1000] [--curves heightmap,heightmap_grid,resolution,instances] [--no-plot]

Heightmap curve: the island's generator (atoll-island-heightmap, seed 7) writes an N x N 16-bit
heightmap; scenes/island.json draws it with terrain.mesh_resolution = min(N, 2049) (the
terrain's limit) at 1280x720 (with --max-image-pixels N*N above the image reader's default
of 8192x8192), with the terrain's level of detail (the tessellation plugin, as the
island is written) and, heightmap_grid, without it (--disable tessellation: the full grid in the
view and in both shadow maps). Resolution curve: scenes/island.json as written at each --size.
Instances curve: the island with its one Fox replaced by N Foxes of the same file on a grid
around it (1.2 units apart), playing the file's three animations in turn: the models plugin draws
the entities sharing a file instanced, one call per primitive and pose.
Each point, in every round (points interleaved, so a load change on a shared machine spreads over
all of them): `atoll bench --sync --json --time-step 0.04 --hold-camera` (median frame, the
animated island from a still camera: the shadow maps redraw what moves) and `ATOLL_STARTUP_TIMES=1
atoll render` (the first frame, GPU drained: shadow maps, uploads, shader variants). Prints the
medians over the rounds and writes DIR/cost_CURVE.csv and, unless --no-plot, DIR/cost_CURVE.png
(gnuplot, pngcairo) for each curve. A benchmark,
not a test: not in ctest.
"""
import argparse, json, os, re, signal, statistics, subprocess, sys, tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))


def bench(atoll, scene, extra, frames):
    out = subprocess.run([atoll, "bench", scene, "--sync", "--json", "--frames", str(frames), "--time-step", "0.04",
                          "--hold-camera"] + extra, check=True, capture_output=True, text=True).stdout
    j = json.loads(out)
    shadow = sum(p["wall_ms"]["median"] for p in j["passes"] if p["name"].startswith("lighting.shadow"))
    return j["frame_ms"]["median"], shadow


def first_frame(atoll, scene, extra, image):
    env = dict(os.environ, ATOLL_STARTUP_TIMES="1")
    r = subprocess.run([atoll, "render", scene, "-o", image] + extra, check=True, capture_output=True, text=True,
                       env=env)
    m = re.search(r"first frame \(GPU drained\)\s+([0-9.]+)", r.stderr)
    if not m:
        sys.exit("no first-frame time in atoll render's output:\n" + r.stderr)
    return float(m.group(1))


def plot(csv, png, xlabel, xcolumn, title, logx):
    script = f"""set terminal pngcairo size 800,480 font ",10"
set output "{png}"
set datafile separator ","
set key autotitle columnhead top left
set title "{title}"
set xlabel "{xlabel}"
set ylabel "ms"
set grid
{"set logscale x 2" if logx else ""}
set logscale y 2
plot "{csv}" using {xcolumn}:3 with linespoints lw 2 title "frame (median, animated)", \\
     "" using {xcolumn}:4 with linespoints lw 2 title "shadow passes of the frame", \\
     "" using {xcolumn}:5 with linespoints lw 2 title "first frame"
"""
    subprocess.run(["gnuplot"], input=script, text=True, check=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--out", default="cost-curves")
    ap.add_argument("--rounds", type=int, default=2)
    ap.add_argument("--frames", type=int, default=5)
    ap.add_argument("--heightmaps", default="513,1025,2049,4097,8193")
    ap.add_argument("--sizes", default="640x360,1280x720,1920x1080,2560x1440,3840x2160")
    ap.add_argument("--instances", default="1,10,100,1000")
    ap.add_argument("--curves", default="heightmap,heightmap_grid,resolution,instances")
    ap.add_argument("--no-plot", action="store_true")
    args = ap.parse_args()
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(1))  # a killed run still removes its files
    atoll = os.path.join(args.build, "bin", "atoll")
    generator = os.path.join(args.build, "bin", "atoll-island-heightmap")
    os.makedirs(args.out, exist_ok=True)
    island = os.path.join(ROOT, "scenes", "island.json")
    image = os.path.join(tempfile.mkdtemp(prefix="atoll-cost-"), "first.png")
    curves = args.curves.split(",")

    points = []  # (curve, x label, x value, scene, extra arguments)
    made = []  # generated files, removed at the end
    if "heightmap" in curves or "heightmap_grid" in curves:
        with open(island) as f:
            scene = json.load(f)
        for n in (int(v) for v in args.heightmaps.split(",")):
            # Beside scenes/island.json, whose models are named relative to the scene's folder.
            base = os.path.join(ROOT, "scenes", f".cost_island_{n}")
            subprocess.run([generator, base + ".png", str(n), "7"], check=True, capture_output=True)
            scene["plugins"]["terrain"]["params"].update(heightmap=os.path.basename(base) + ".png",
                                                         mesh_resolution=min(n, 2049))
            with open(base + ".json", "w") as f:
                json.dump(scene, f)
            made += [base + ".png", base + ".json"]
            limit = ["--max-image-pixels", str(n * n)] if n > 8192 else []
            if "heightmap" in curves:
                points.append(("heightmap", f"{n}x{n}", n, base + ".json", limit))
            if "heightmap_grid" in curves:
                points.append(("heightmap_grid", f"{n}x{n}", n, base + ".json", ["--disable", "tessellation"] + limit))
    if "resolution" in curves:
        for size in args.sizes.split(","):
            w, h = (int(v) for v in size.split("x"))
            points.append(("resolution", size, w * h / 1e6, island, ["--size", size]))

    if "instances" in curves:
        for n in (int(v) for v in args.instances.split(",")):
            with open(island) as f:
                scene = json.load(f)
            models = scene["plugins"]["models"]["entities"]["model"]
            fox = next(m for m in models if m["name"] == "fox")
            models.remove(fox)
            side = max(1, round(n ** 0.5))
            for k in range(n):
                row, column = divmod(k, side)
                x = fox["position"][0] + 1.2 * (column - (side - 1) / 2)
                z = fox["position"][2] + 1.2 * (row - (side - 1) / 2)
                models.append(dict(fox, name=f"fox{k}", position=[x, fox["position"][1], z], animation=k % 3))
            base = os.path.join(ROOT, "scenes", f".cost_island_foxes_{n}")
            with open(base + ".json", "w") as f:
                json.dump(scene, f)
            made.append(base + ".json")
            points.append(("instances", str(n), n, base + ".json", []))

    results = {p[:3]: ([], [], []) for p in points}
    try:
        measure(args, atoll, points, results, image)
    finally:
        for path in made:
            os.remove(path)
    write(args, results)


def measure(args, atoll, points, results, image):
    for r in range(args.rounds):
        for curve, label, x, scene, extra in points:
            frame, shadow = bench(atoll, scene, extra, args.frames)
            first = first_frame(atoll, scene, extra, image)
            f, s, ff = results[(curve, label, x)]
            f.append(frame), s.append(shadow), ff.append(first)
            print(f"round {r + 1} {curve} {label}: frame {frame:.1f} ms (shadow passes {shadow:.1f}), "
                  f"first frame {first:.1f} ms", flush=True)


def write(args, results):
    for curve, xname, xcolumn, title, logx in (
            ("heightmap", "heightmap texels per side", 2, "The island against its heightmap's size (1280x720)", True),
            ("heightmap_grid", "heightmap texels per side", 2,
             "The same, --disable tessellation: the full grid, also in the shadow maps", True),
            ("resolution", "megapixels", 2, "The island against the output resolution", True),
            ("instances", "Foxes (one file, drawn instanced)", 2, "The island against the number of Foxes (1280x720)",
             True)):
        rows = [(k[1], k[2]) + tuple(statistics.median(v) for v in vals) for k, vals in results.items()
                if k[0] == curve]
        if not rows:
            continue
        csv = os.path.join(args.out, f"cost_{curve}.csv")
        with open(csv, "w") as f:
            f.write(f"{curve},x,frame_ms,shadow_ms,first_frame_ms\n")
            for row in rows:
                f.write(f"{row[0]},{row[1]:g},{row[2]:.2f},{row[3]:.2f},{row[4]:.2f}\n")
        print(open(csv).read(), end="")
        if not args.no_plot:
            plot(csv, os.path.join(args.out, f"cost_{curve}.png"), xname, xcolumn, title, logx)


if __name__ == "__main__":
    main()
