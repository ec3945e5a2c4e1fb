#!/usr/bin/python3
"""Times analogy_render end to end, per stage, and prints a table of medians.

Each case (mesh, size, threads) runs --runs times; every run writes --stats and the table gives
the median of each of its timings_ms (load, render, init, synthesis, silhouette, write, total),
with the mesh's triangle count and the drawn pixel counts, and the median CPU time (user + system)
of the whole process ("cpu"), which a busy machine inflates less than the wall times. The synthesis
and silhouette columns should grow with the pixels and not with the triangles (only load and
render should). --preset paper (the default here) times the paper's targeted search; --preset ""
passes no preset (for an analogy_render from before the flag existed).

  /usr/bin/python3 modules/synth/scripts/time_stages.py --app build-speed/apps/analogy_render/analogy_render \\
      --style data/styles/pencil_hatching.json --mesh data/meshes/bunny.obj --sizes 400 800 1600 --threads 1 0
"""
import argparse
import json
import os
import resource
import statistics
import subprocess
import sys
import tempfile
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "bench"))
from markdown import print_table  # noqa: E402 (bench/markdown.py)

STAGES = ["load", "render", "init", "synthesis", "silhouette", "write", "total"]


def triangles(path):
    """Triangles of an OBJ after fan triangulation (other formats: '?')."""
    if not path.endswith(".obj"):
        return "?"
    n = 0
    with open(path) as f:
        for line in f:
            if line.startswith("f "):
                n += max(0, len(line.split()) - 3)
    return n


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--app", required=True, help="analogy_render executable")
    ap.add_argument("--style", required=True, help="atlas JSON")
    ap.add_argument("--mesh", nargs="+", required=True, help="meshes (OBJ for a triangle count)")
    ap.add_argument("--sizes", nargs="+", type=int, default=[800], help="square output sizes, px")
    ap.add_argument("--threads", nargs="+", type=int, default=[1, 0], help="--threads values (0 = all cores)")
    ap.add_argument("--runs", type=int, default=5, help="runs per case (median)")
    ap.add_argument("--preset", default="paper", help='analogy_render --preset ("" = none)')
    ap.add_argument("--extra", nargs=argparse.REMAINDER, default=[], help="more analogy_render flags")
    a = ap.parse_args()

    head = ["mesh", "tris", "size", "thr", "object", "band"] + STAGES + ["synth+sil", "cpu"]
    rows = []
    with tempfile.TemporaryDirectory() as tmp:
        out, st = os.path.join(tmp, "out.png"), os.path.join(tmp, "stats.json")
        for mesh in a.mesh:
            tris = triangles(mesh)
            for size in a.sizes:
                for thr in a.threads:
                    runs, cpus = [], []
                    for _ in range(a.runs):
                        cmd = [a.app, "--style", a.style, "--mesh", mesh, "--width", str(size), "--height",
                               str(size), "--threads", str(thr), "--out", out, "--stats", st] + a.extra
                        if a.preset:
                            cmd += ["--preset", a.preset]
                        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
                        subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
                        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
                        cpus.append(1000 * (r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime))
                        with open(st) as f:
                            runs.append(json.load(f))
                    med = {s: statistics.median(r["timings_ms"][s] for r in runs) for s in STAGES}
                    med["synth+sil"] = statistics.median(
                        r["timings_ms"]["synthesis"] + r["timings_ms"]["silhouette"] for r in runs)
                    px = runs[0]["pixels"]
                    rows.append([os.path.basename(mesh), str(tris), str(size), str(thr), str(px["object"]),
                                 str(px["band"])] + ["%.1f" % med[s] for s in STAGES + ["synth+sil"]] +
                                ["%.0f" % statistics.median(cpus)])
    print("medians of %d runs, ms (cpu: the whole process, user + system)" % a.runs)
    print_table(head, rows)
    return 0


if __name__ == "__main__":
    sys.exit(main())
