#!/usr/bin/python3
"""Runs a grid of search strategies over inputs through Dask and writes a CSV, plots, a montage and
an HTML page (see python/experiments/README.md).

  PYTHONPATH=build/python /usr/bin/python3 python/experiments/run.py            # default grid
  PYTHONPATH=build/python /usr/bin/python3 python/experiments/run.py --quick    # seconds
  ... run.py --scheduler tcp://host:8786                                        # an existing cluster
"""
import argparse
import csv
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
if HERE not in sys.path:
    sys.path.insert(0, HERE)

import numpy as np  # noqa: E402

import grid  # noqa: E402
import report  # noqa: E402

MAIN = ["envmap", "targeted", "coherent", "full-flann"]
ABLATIONS = [n for n, v in grid.STRATEGIES.items() if v[3] == "ablation"]


SHARED_DATA = os.path.join(grid.REPO, "..", "shared", "data")
# Real style spheres tried by default when the team's shared data sits beside the repo (never
# copied into it): every drawing in drawn/ and a few matcaps with texture of their own.
DEFAULT_REAL = [os.path.join(SHARED_DATA, "drawn")] + [
    os.path.join(SHARED_DATA, "matcaps", f) for f in ("pmndrs_0256.png", "pmndrs_0244.png", "pmndrs_0001.png")]
IMAGE_EXT = (".png", ".jpg", ".jpeg", ".bmp", ".exr")


def real_files(paths):
    """Image files among `paths` (files, or folders: their images, not recursing), sorted, existing only."""
    out = []
    for p in paths:
        if os.path.isdir(p):
            out += sorted(os.path.join(p, f) for f in os.listdir(p) if f.lower().endswith(IMAGE_EXT))
        elif os.path.isfile(p):
            out.append(p)
    return [os.path.abspath(f) for f in out]


def default_grid(available, real=()):
    """About 8 minutes on the 2-core box. Each case is (input spec, strategy, set):
    main: 5 procedural styles x (sphere, torus, bunny) at 160 px from a 128 px atlas, every strategy
    but full-exact; large: the styles on a 320 px sphere and torus (objects ~270 px, twice the
    atlas) with the main strategies; tiny: the styles on 64 px spheres with full-exact; bundled:
    the bundled style spheres on the bundled meshes; real: real drawn spheres and matcaps (`real`)
    on the bundled meshes, main strategies, no truth."""
    cases = []
    main = [s for s in MAIN if s in available]
    strategies = main + [s for s in ABLATIONS if s in available]
    for style in grid.STYLES:
        for target in ("sphere", "torus", "bunny"):
            spec = ("procedural", style, target, 160, 128)
            cases += [(spec, s, "main") for s in strategies + [grid.FLOOR]]
    for style in grid.STYLES:
        for target in ("sphere", "torus"):
            spec = ("procedural", style, target, 320, 128)
            cases += [(spec, s, "large") for s in main + [grid.FLOOR]]
    for style in grid.STYLES:
        tiny = ("procedural", style, "sphere", 64, 64)
        cases += [(tiny, s, "tiny") for s in ["envmap", "targeted", "full-flann", "full-exact", grid.FLOOR]
                  + (["coherent"] if "coherent" in available else [])]
    bundled = sorted(f for f in os.listdir(os.path.join(grid.REPO, "data", "styles")) if f.endswith(".json"))
    for style in bundled:
        for mesh in ("bunny", "torus_knot"):
            cases += [(("bundled", style, mesh, 160, 0), s, "bundled") for s in main]
    for path in real:
        for mesh in ("bunny", "torus_knot"):
            cases += [(("real", path, mesh, 160, grid.REAL_ATLAS), s, "real") for s in main]
    return cases


def quick_grid(available, real=()):
    """A few seconds: two styles on a 64 px sphere from a 48 px atlas (magnified 1.7x), one bundled
    style, and the `real` images (none by default) on a 64 px sphere."""
    cases = []
    for style in ("hatching", "stipple"):
        spec = ("procedural", style, "sphere", 64, 48)
        cases += [(spec, s, "main") for s in ["envmap", "targeted", "full-exact", "window-3", grid.FLOOR]
                  + (["coherent"] if "coherent" in available else [])]
    spec = ("bundled", "pencil_hatching.json", "sphere", 64, 0)
    cases += [(spec, s, "bundled") for s in ["envmap", "targeted"]]
    for path in real:
        cases += [(("real", path, "sphere", 64, 48), s, "real") for s in ["envmap", "targeted"]]
    return cases


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="the tiny grid (seconds; run by the test suite)")
    ap.add_argument("--out", default=None, help="output folder (default out/experiments/default or .../quick)")
    ap.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a local cluster)")
    ap.add_argument("--worker-repo", default=None, metavar="PATH",
                    help="with --scheduler: the stylespheres checkout on the workers (default: this one's path)")
    ap.add_argument("--workers", type=int, default=2, help="local cluster worker processes (one thread each)")
    ap.add_argument("--strategies", default=None, help="comma list: keep only these strategies (and floor)")
    ap.add_argument("--real", action="append", default=None, metavar="PATH",
                    help="a real style sphere (a drawing or scan, calibrated by ss.calibrate; or a matcap, in a "
                         "folder named matcaps*), or a folder of them; repeatable. Default grid: ../shared/data's "
                         "drawn/ and three matcaps when present; --quick: none. --real none: none")
    args = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster, as_completed

    out = args.out or os.path.join(grid.REPO, "out", "experiments", "quick" if args.quick else "default")
    os.makedirs(os.path.join(out, "images"), exist_ok=True)
    available = grid.available_strategies()
    real_paths = args.real if args.real is not None else ([] if args.quick else DEFAULT_REAL)
    real = real_files([p for p in real_paths if p != "none"])
    if real_paths and real_paths != ["none"] and not real:
        print("no real style spheres found (" + ", ".join(real_paths) + "): the real set is skipped", flush=True)
    cases = quick_grid(available, real) if args.quick else default_grid(available, real)
    if args.strategies:
        keep = set(args.strategies.split(",")) | {grid.FLOOR}
        cases = [c for c in cases if c[1] in keep]

    t0 = time.perf_counter()
    if args.scheduler:
        cluster, client = None, Client(args.scheduler)
    else:
        # Workers are processes that import stylespheres and grid: hand them our sys.path.
        os.environ["PYTHONPATH"] = os.pathsep.join([HERE] + [p for p in sys.path if p])
        cluster = LocalCluster(n_workers=args.workers, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=40)
        client = Client(cluster)
    if args.scheduler:
        here = grid.REPO  # before the upload: an in-process worker reloads grid in this process
        client.upload_file(os.path.join(HERE, "grid.py"))
        client.run(grid.set_repo, args.worker_repo or here)
        grid.set_repo(here)
    try:
        # Cases of one input are adjacent, so each worker's input cache serves most of them.
        futures = {client.submit(grid.run_case, spec, s, key=f"case-{i}", pure=False): name
                   for i, (spec, s, name) in enumerate(cases)}
        rows = []
        done = 0
        for fut in as_completed(list(futures)):
            row, img = fut.result()
            row["set"] = futures[fut]
            stem = os.path.join("images", row["input"].replace("/", "_") + "__")
            atlas = row.pop("_atlas", None)
            if atlas is not None:
                report.save_png(os.path.join(out, stem + "atlas.png"), atlas)
                row["atlas_image"] = stem + "atlas.png"
            if img is not None:
                report.save_png(os.path.join(out, stem + row["strategy"] + ".png"), img)
                row["image"] = stem + row["strategy"] + ".png"
            else:
                print(f"{row['input']} {row['strategy']}: {row.get('error', 'no output')}", flush=True)
            rows.append(row)
            done += 1
            if not args.quick and done % 20 == 0:
                print(f"{done}/{len(cases)} cases, {time.perf_counter() - t0:.0f} s", flush=True)
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    grid_s = time.perf_counter() - t0

    rows.sort(key=lambda r: (r["input"], r["strategy"]))
    report.add_gap_share(rows)
    csv_path = os.path.join(out, "results.csv")
    keys = []
    for r in rows:
        keys += [k for k in r if k not in keys]
    with open(csv_path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=keys, restval="")
        w.writeheader()
        w.writerows(rows)
    summary = report.summarise(rows, report.input_sets(rows)["main"])
    report.write_all(out, rows, summary, grid_s, quick=args.quick)
    print(f"{len(rows)} cases in {grid_s:.1f} s -> {csv_path}, {os.path.join(out, 'index.html')}")
    print(report.findings_text(rows))
    return 0


if __name__ == "__main__":
    sys.exit(main())
