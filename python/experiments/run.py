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
ABLATIONS = [n for n, v in grid.STRATEGIES.items() if v[2] == "ablation"]


def default_grid(available):
    """About 8 minutes on the 2-core box: 5 procedural styles x (sphere, torus, bunny) at 160 px from a
    128 px atlas with every strategy but full-exact; full-exact on the 64 px spheres; the bundled
    style spheres on the bundled meshes with the main strategies."""
    cases = []
    main = [s for s in MAIN if s in available]
    strategies = main + [s for s in ABLATIONS if s in available]
    for style in grid.STYLES:
        for target in ("sphere", "torus", "bunny"):
            spec = ("procedural", style, target, 160, 128)
            cases += [(spec, s) for s in strategies + [grid.FLOOR]]
        tiny = ("procedural", style, "sphere", 64, 64)
        cases += [(tiny, s) for s in ["envmap", "targeted", "full-flann", "full-exact", grid.FLOOR]
                  + (["coherent"] if "coherent" in available else [])]
    bundled = sorted(f for f in os.listdir(os.path.join(grid.REPO, "data", "styles")) if f.endswith(".json"))
    for style in bundled:
        for mesh in ("bunny", "torus_knot"):
            spec = ("bundled", style, mesh, 160, 0)
            cases += [(spec, s) for s in main]
    return cases


def quick_grid(available):
    """A few seconds: two styles on a 64 px sphere from a 48 px atlas (magnified 1.7x), and one bundled style."""
    cases = []
    for style in ("hatching", "stipple"):
        spec = ("procedural", style, "sphere", 64, 48)
        cases += [(spec, s) for s in ["envmap", "targeted", "full-exact", "window-3", grid.FLOOR]
                  + (["coherent"] if "coherent" in available else [])]
    spec = ("bundled", "pencil_hatching.json", "sphere", 64, 0)
    cases += [(spec, s) for s in ["envmap", "targeted"]]
    return cases


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--quick", action="store_true", help="the tiny grid (seconds; run by the test suite)")
    ap.add_argument("--out", default=None, help="output folder (default out/experiments/default or .../quick)")
    ap.add_argument("--scheduler", default=None, help="address of an existing Dask scheduler (default: a local cluster)")
    ap.add_argument("--workers", type=int, default=2, help="local cluster worker processes (one thread each)")
    ap.add_argument("--strategies", default=None, help="comma list: keep only these strategies (and floor)")
    args = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster, as_completed

    out = args.out or os.path.join(grid.REPO, "out", "experiments", "quick" if args.quick else "default")
    os.makedirs(os.path.join(out, "images"), exist_ok=True)
    available = grid.available_strategies()
    cases = quick_grid(available) if args.quick else default_grid(available)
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
        client.upload_file(os.path.join(HERE, "grid.py"))
    try:
        # Cases of one input are adjacent, so each worker's input cache serves most of them.
        futures = [client.submit(grid.run_case, spec, s, key=f"case-{i}", pure=False) for i, (spec, s) in enumerate(cases)]
        rows = []
        done = 0
        for fut in as_completed(futures):
            row, img = fut.result()
            rel = os.path.join("images", row["input"].replace("/", "_") + "__" + row["strategy"] + ".png")
            report.save_png(os.path.join(out, rel), img)
            row["image"] = rel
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
