#!/usr/bin/python3
"""Whole-process times of analogy_render as a user scripting renders feels them, as a table of medians.

For each program given (--app NAME=PATH; several are run in turn, round by round, so that a before
and an after share the machine's load), each case runs --runs times:
  help      `--help` (start-up, the parser and exit: no image work)
  version   `--version`
  render-T  a render from normal-map files (the 800 x 800 sphere of synth_bench, radius 0.45 of
            the side, as a 16-bit normal map and an 8-bit mask) with a bundled 256 px atlas style,
            --threads T for each T in --threads
  turntable with --turntable N: a turntable of the bundled bunny, N frames over 30 degrees at the
            same size (--frames N --orbit 30, the sequence pipeline: G-buffer, synthesis and
            write, frame t written while t + 1 is drawn); its columns are the stats' per_frame
            and per_frame_after_first (each frame after the first: the pipeline's rate)
The table gives the median wall time of the process, its CPU (user + system) and, for the
renders, the medians of --stats's stages (load, init, synthesis, silhouette, write, total) and of
start = wall - total: what the process spends outside main's clock (the dynamic loader, static
initialisers, exit). The load average is printed before and after: the machine is shared.
Then each program's medians against issue 23's targets (TARGETS), met or not.

  /usr/bin/python3 bench/process_times.py --app before=/tmp/analogy_render_main \\
      --app after=build/apps/analogy_render/analogy_render --runs 11
"""
import argparse
import json
import math
import os
import resource
import statistics
import struct
import subprocess
import sys
import tempfile
import time
import zlib
from markdown import print_table  # bench/markdown.py, beside this script

STAGES = ["load", "init", "synthesis", "silhouette", "write", "total"]
# Issue 23's targets at 800 x 800 from a 256 px atlas: (what, case, column, at most ms).
TARGETS = [
    ("--help", "help", "wall", 30),
    ("whole process, 1 thread", "render-1", "wall", 100),
    ("whole process, 2 threads", "render-2", "wall", 100),
    ("synthesis + silhouette, 1 thread", "render-1", "synth+sil", 27),
    ("synthesis + silhouette, 2 threads", "render-2", "synth+sil", 20),
    ("turntable frame", "turntable", "per_frame", 60),
    ("turntable frame after the first", "turntable", "after_first", 60),
]


def write_png(path, width, height, bit_depth, colour_type, rows):
    """A PNG from rows of raw samples (bytes, big-endian for 16 bit), unfiltered."""
    def chunk(kind, data):
        return struct.pack(">I", len(data)) + kind + data + struct.pack(">I", zlib.crc32(kind + data) & 0xFFFFFFFF)
    raw = b"".join(b"\0" + r for r in rows)
    ihdr = struct.pack(">IIBBBBB", width, height, bit_depth, colour_type, 0, 0, 0)
    with open(path, "wb") as f:
        f.write(b"\x89PNG\r\n\x1a\n" + chunk(b"IHDR", ihdr) + chunk(b"IDAT", zlib.compress(raw, 6)) + chunk(b"IEND", b""))


def sphere_maps(folder, size):
    """normals.png (n * 0.5 + 0.5, 16 bit) and mask.png of synth_bench's sphere target."""
    c, r = (size - 1) / 2.0, 0.45 * size
    normal_rows, mask_rows = [], []
    for y in range(size):
        n, m = bytearray(6 * size), bytearray(size)
        for x in range(size):
            nx, ny = (x - c) / r, -(y - c) / r
            rr = nx * nx + ny * ny
            if rr >= 1:
                continue
            v = (nx, ny, math.sqrt(1 - rr))
            struct.pack_into(">HHH", n, 6 * x, *(round((k * 0.5 + 0.5) * 65535) for k in v))
            m[x] = 255
        normal_rows.append(bytes(n))
        mask_rows.append(bytes(m))
    normals, mask = os.path.join(folder, "normals.png"), os.path.join(folder, "mask.png")
    write_png(normals, size, size, 16, 2, normal_rows)
    write_png(mask, size, size, 8, 0, mask_rows)
    return normals, mask


def timed(cmd):
    """(wall ms, CPU ms) of one process; raises if it fails."""
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    subprocess.run(cmd, check=True, stdout=subprocess.DEVNULL)
    wall = 1000 * (time.perf_counter() - t0)
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return wall, 1000 * (r1.ru_utime - r0.ru_utime + r1.ru_stime - r0.ru_stime)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--app", action="append", required=True, help="NAME=PATH of an analogy_render (repeat)")
    here = os.path.dirname(os.path.abspath(__file__))
    ap.add_argument("--style", default=os.path.join(here, "..", "data", "styles", "pencil_hatching.json"),
                    help="atlas JSON (default: the bundled pencil hatching, 256 px)")
    ap.add_argument("--size", type=int, default=800, help="the square normal map's side, px")
    ap.add_argument("--threads", nargs="+", type=int, default=[1, 2], help="--threads of the renders")
    ap.add_argument("--runs", type=int, default=11, help="runs of each case per program (median)")
    ap.add_argument("--turntable", type=int, default=0, metavar="N", help="also a turntable of N frames (0: none)")
    ap.add_argument("--mesh", default=os.path.join(here, "..", "data", "meshes", "bunny.obj"), help="the turntable's mesh")
    ap.add_argument("--extra", nargs=argparse.REMAINDER, default=[], help="more flags for the renders")
    a = ap.parse_args()
    apps = [tuple(s.split("=", 1)) if "=" in s else (s, s) for s in a.app]

    print("load average before: %.1f %.1f %.1f" % os.getloadavg())
    with tempfile.TemporaryDirectory() as tmp:
        normals, mask = sphere_maps(tmp, a.size)
        out, stats = os.path.join(tmp, "out.png"), os.path.join(tmp, "stats.json")
        cases = [("help", ["--help"]), ("version", ["--version"])]
        for t in a.threads:
            cases.append(("render-%d" % t, ["--style", a.style, "--normals", normals, "--mask", mask, "--out", out,
                                             "--stats", stats, "--threads", str(t)] + a.extra))
        if a.turntable > 0:
            cases.append(("turntable", ["--style", a.style, "--mesh", a.mesh, "--width", str(a.size), "--height",
                                        str(a.size), "--frames", str(a.turntable), "--orbit", "30", "--out",
                                        os.path.join(tmp, "turn_%04d.png"), "--stats", stats] + a.extra))
        got = {(n, c): [] for n, _ in apps for c, _ in cases}
        for _ in range(a.runs):
            for case, args in cases:
                for name, path in apps:  # the programs in turn: the same load for each
                    wall, cpu = timed([path] + args)
                    row = {"wall": wall, "cpu": cpu}
                    if case.startswith("render"):
                        with open(stats) as f:
                            t = json.load(f)["timings_ms"]
                        row.update({s: t[s] for s in STAGES})
                        row["start"] = wall - t["total"]
                        row["synth+sil"] = t["synthesis"] + t["silhouette"]
                    elif case == "turntable":
                        with open(stats) as f:
                            t = json.load(f)["timings_ms"]
                        row["per_frame"] = t["per_frame"]
                        if "per_frame_after_first" in t:  # not in older programs' stats
                            row["after_first"] = t["per_frame_after_first"]
                    got[(name, case)].append(row)
    print("load average after: %.1f %.1f %.1f" % os.getloadavg())

    head = ["program", "case", "wall", "cpu", "start"] + STAGES + ["synth+sil", "per_frame", "after_first"]
    rows = []
    for case, _ in cases:
        for name, _ in apps:
            runs = got[(name, case)]
            cols = []
            for h in head[2:]:
                cols.append("%.1f" % statistics.median(r[h] for r in runs) if h in runs[0] else "")
            rows.append([name, case] + cols)
    print("medians of %d runs, ms (wall and cpu of the whole process; start = wall - total)" % a.runs)
    print_table(head, rows)
    print("targets (issue 23), medians:")
    for what, case, column, limit in TARGETS:
        if (apps[0][0], case) not in got:
            continue
        cells = []
        for name, _ in apps:
            if column not in got[(name, case)][0]:
                continue  # an older program's stats
            v = statistics.median(r[column] for r in got[(name, case)])
            cells.append("%s %.1f %s" % (name, v, "met" if v <= limit else "not met"))
        print("  %-34s <= %3d ms: %s" % (what, limit, "; ".join(cells)))
    return 0


if __name__ == "__main__":
    sys.exit(main())
