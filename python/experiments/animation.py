#!/usr/bin/python3
"""How much animation pops: the warping error (Lai et al. 2018) of turntables along the renderer's
exact motion, disoccluded pixels left out, for the temporal mode, independent default frames, the
paper preset and the lit sphere; and each temporal frame's share of the texture gap against a still
of the same view (procedural styles: the truth is the style's own drawing of the frame).

  PYTHONPATH=build/python /usr/bin/python3 python/experiments/animation.py           # a few minutes
  ... animation.py --size 96 --frames 4 --meshes bunny --styles pencil_hatching       # seconds
  ... animation.py --plot docs/images/animation_warping_error.png

Each case (mesh, style, degrees a frame, mode) is one task on a local Dask cluster (the engine of
python/experiments/run.py), rendered by ss.render_sequence. Orthographic, fill 0.9. Prints two
markdown tables: the mean warping error per frame pair (and its ratio to the lit sphere's: on the
whole frame, the object alone, the object RIM_PX inside its silhouette, the whole frame with the
band moving with the silhouette, the outline floor, and the object's share of the whole frame's
error plus the floor: the whole frame's score with this object error and the style's outline, as
frame t draws it by distance, moving exactly with the silhouette), and the texture gap closed per
frame, temporal against the still of the same view.
"""
import argparse
import os
import sys
import time

import numpy as np

HERE = os.path.dirname(os.path.abspath(__file__))
REPO = os.path.abspath(os.path.join(HERE, "..", ".."))

import stylespheres as ss  # noqa: E402

MESHES = ["bunny", "torus_knot"]
STYLES = ["pencil_hatching", "ink_stipple", "watercolor_wash", "toon_grain_outlined"]
STEPS = [0.25, 1.0, 4.0]
MODES = ["temporal", "independent", "paper", "lit sphere"]


def options(mode):
    if mode == "temporal":
        return ss.SynthOptions()
    if mode == "independent":
        return ss.SynthOptions(temporal=False)
    if mode == "paper":
        return ss.SynthOptions.preset("paper")
    return ss.SynthOptions(search="envmap")


def camera(size):
    return ss.Camera(width=size, height=size, ortho=True, fill=0.9)


# The silhouette's own marks (an outline, a wash's pooled edge) follow the silhouette on screen,
# where the measure expects the backdrop to stay put and the surface to move: the third figure
# leaves out the pixels within this many px of it.
RIM_PX = 4


def inside(mask, px):
    """`mask` less its pixels within `px` steps (4-neighbour) of a pixel outside it."""
    kept = mask.copy()
    for _ in range(px):
        shrunk = kept.copy()
        shrunk[1:] &= kept[:-1]
        shrunk[:-1] &= kept[1:]
        shrunk[:, 1:] &= kept[:, :-1]
        shrunk[:, :-1] &= kept[:, 1:]
        shrunk[0, :] = shrunk[-1, :] = shrunk[:, 0] = shrunk[:, -1] = False
        kept = shrunk
    return kept


# The fourth figure moves each silhouette-band pixel of frame t (off the object in both frames) with
# its nearest silhouette point: that pixel's exact motion, or the first one's inward from it (up to
# this many px on) whose surface point frame t + 1 sees. An outline that follows the silhouette then
# counts as still, as a flow estimate would see it (Lai et al. measure along optical flow); the
# other figures hold the backdrop still.
SILHOUETTE_REACH = 3


def band_motion(gbuffer, motion, disocclusion, next_mask):
    """The motion and disocclusion mask with frame t's band pixels moved with their nearest silhouette
    point; a band pixel is left out when that point was not seen or it lands on frame t + 1's object."""
    motion = np.array(motion, dtype=np.float32)
    left_out = np.asarray(disocclusion) > 0
    mask = np.asarray(gbuffer.mask) > 0
    nearest = np.asarray(gbuffer.nearest)
    h, w = mask.shape
    ys, xs = np.nonzero((nearest[..., 0] >= 0) & ~mask)
    moved = np.zeros(len(ys), dtype=bool)
    for k in range(SILHOUETTE_REACH + 1):
        sx, sy = nearest[ys, xs, 0].astype(np.float64), nearest[ys, xs, 1].astype(np.float64)
        ux, uy = sx - xs, sy - ys
        length = np.maximum(np.hypot(ux, uy), 1e-9)
        px = np.clip(np.floor(sx + k * ux / length + 0.5).astype(int), 0, w - 1)
        py = np.clip(np.floor(sy + k * uy / length + 0.5).astype(int), 0, h - 1)
        seen = ~moved & mask[py, px] & ~(np.asarray(disocclusion)[py, px] > 0)
        motion[ys[seen], xs[seen]] = motion[py[seen], px[seen]]
        moved |= seen
    lx = np.floor(xs + motion[ys, xs, 0] + 0.5).astype(int)
    ly = np.floor(ys + motion[ys, xs, 1] + 0.5).astype(int)
    inside_image = (lx >= 0) & (ly >= 0) & (lx < w) & (ly < h)
    on_next = np.zeros(len(ys), dtype=bool)
    on_next[inside_image] = np.asarray(next_mask)[ly[inside_image], lx[inside_image]] > 0
    left_out[ys, xs] = ~moved | on_next
    return motion, left_out.astype(np.uint8) * 255


def luminance(rgb):
    rgb = np.asarray(rgb, dtype=np.float64)
    return 0.299 * rgb[..., 0] + 0.587 * rgb[..., 1] + 0.114 * rgb[..., 2]


def outline_floor(a, b, disocclusion):
    """The part of the whole-frame warping error that any outline drawn as a function of the distance
    to the silhouette alone must take on this measure: frame t's mean luminance at each distance off
    the object (to 1/4 px; the paper's beyond the band) as the outline of both frames, its squared
    change over the measured pixels off the object in both, over every measured pixel."""
    left_out = np.asarray(disocclusion) > 0
    la = luminance(a.result.rgb)
    off_a, off_b = np.asarray(a.gbuffer.mask) == 0, np.asarray(b.gbuffer.mask) == 0
    da, db = np.asarray(a.gbuffer.band_distance), np.asarray(b.gbuffer.band_distance)
    key_a = np.where(np.isfinite(da), np.round(np.nan_to_num(da, posinf=0) * 4), -1).astype(int)
    key_b = np.where(np.isfinite(db), np.round(np.nan_to_num(db, posinf=0) * 4), -1).astype(int)
    paper = float(np.median(la[off_a & (key_a < 0)]))
    profile = np.full(max(key_a.max(), key_b.max()) + 2, paper)
    for k in np.unique(key_a[off_a & (key_a >= 0)]):
        profile[k] = la[off_a & (key_a == k)].mean()
    measured = ~left_out & off_a & off_b
    change = (profile[key_a] - profile[key_b]) ** 2  # key -1 reads the last entry, the paper's
    return float(change[measured].sum() / max(1, int((~left_out).sum())))


def warping_case(mesh, style, step, mode, size, frames):
    """The warping error of each frame pair of one turntable: over every pixel the measure keeps, over
    the object's alone (frame t's mask: the silhouette band around it, which the lit sphere does not
    draw, left out) and over the object's more than RIM_PX from its silhouette."""
    atlas = ss.Atlas.load(os.path.join(REPO, "data", "styles", style + ".json"))
    seq = ss.render_sequence(atlas, os.path.join(REPO, "data", "meshes", mesh + ".obj"), frames=frames,
                             orbit=step * frames, camera=camera(size), options=options(mode), motion=True)
    errors = []
    for a, b in zip(seq, seq[1:]):
        m = b.motion_from_previous
        whole = ss.warping_error(a.result.rgb, b.result.rgb, m["motion"], m["disocclusion"])["mean_squared"]
        left_out = np.asarray(m["disocclusion"]) > 0
        on_object = np.asarray(a.gbuffer.mask) > 0
        parts = [whole]
        for kept in (on_object, inside(on_object, RIM_PX)):
            parts.append(ss.warping_error(a.result.rgb, b.result.rgb, m["motion"],
                                          (left_out | ~kept).astype(np.uint8) * 255)["mean_squared"])
        motion, mask = band_motion(a.gbuffer, m["motion"], m["disocclusion"], b.gbuffer.mask)
        parts.append(ss.warping_error(a.result.rgb, b.result.rgb, motion, mask)["mean_squared"])
        parts.append(outline_floor(a, b, m["disocclusion"]))
        # The object's share of the whole-frame error: its error over its own pixels, over every
        # measured pixel's count (what the whole frame sums to beside the pixels off the object).
        object_pixels = int((~left_out & on_object).sum())
        parts.append(parts[1] * object_pixels / max(1, int((~left_out).sum())))
        errors.append(tuple(parts))
    return (mesh, style, step, mode), errors


def gap_case(mesh, style, step, size, frames):
    """Per frame: the texture gap closed (0 = the lit sphere, 1 = another drawing of the style) by the
    temporal frame and by a still of the same view."""
    path = os.path.join(REPO, "data", "styles", style + ".json")
    atlas = ss.Atlas.load(path)
    so = ss.procedural.StyleOptions.from_atlas(path)
    fo = ss.procedural.StyleOptions.from_atlas(path)
    fo.seed = so.seed + 1
    seq = ss.render_sequence(atlas, os.path.join(REPO, "data", "meshes", mesh + ".obj"), frames=frames,
                             orbit=step * frames, camera=camera(size), motion=False)
    compare = ss.metrics.compare
    rows = []
    for f in seq:
        gb = f.gbuffer
        truth = np.asarray(ss.procedural.draw(gb, so))
        floor = compare(np.asarray(ss.procedural.draw(gb, fo)), truth, gb).object.band_energy_distance
        lit = compare(np.asarray(ss.synthesize(atlas, gb, ss.SynthOptions(search="envmap")).rgb), truth, gb)
        still = compare(np.asarray(ss.synthesize(atlas, gb, ss.SynthOptions()).rgb), truth, gb)
        frame = compare(np.asarray(f.result.rgb), truth, gb)
        span = lit.object.band_energy_distance - floor
        rows.append(((lit.object.band_energy_distance - frame.object.band_energy_distance) / span,
                     (lit.object.band_energy_distance - still.object.band_energy_distance) / span))
    return (mesh, style, step), rows


def mean_error(table, mesh, style, step, mode, part=0):
    """The mean over frame pairs of the warping error over every pixel (part 0), the object's (1),
    the object's away from the silhouette (2), or every pixel with the band moving with the
    silhouette (3), or the outline floor (4, outline_floor), or the object's share of part 0 (5)."""
    return float(np.mean([e[part] for e in table[(mesh, style, step, mode)]]))


def plot(path, table, meshes, styles, steps):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig, axes = plt.subplots(1, len(meshes), figsize=(5 * len(meshes), 3.6), squeeze=False)
    for ax, mesh in zip(axes[0], meshes):
        for mode, style_mark in zip(MODES, ["o-", "s--", "^:", "k-"]):
            # The mean over styles of each style's error over the lit sphere's.
            ratios = [np.mean([mean_error(table, mesh, s, st, mode) / mean_error(table, mesh, s, st, "lit sphere")
                               for s in styles]) for st in steps]
            ax.plot(steps, ratios, style_mark, label=mode)
        for part, label, alpha in ((1, "temporal, object only", 0.55), (2, f"temporal, {RIM_PX} px inside", 0.3)):
            shares = [np.mean([mean_error(table, mesh, s, st, "temporal", part) /
                               mean_error(table, mesh, s, st, "lit sphere", part) for s in styles]) for st in steps]
            ax.plot(steps, shares, "o-", color="C0", alpha=alpha, label=label)
        ax.set_xscale("log")
        ax.set_xticks(steps)
        ax.set_xticklabels([f"{s:g}" for s in steps])
        ax.set_xlabel("degrees a frame")
        ax.set_ylabel("warping error / lit sphere's")
        ax.set_title(f"{mesh} turntable, mean over {len(styles)} styles")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=110)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--size", type=int, default=200)
    ap.add_argument("--frames", type=int, default=8)
    ap.add_argument("--meshes", default=",".join(MESHES))
    ap.add_argument("--styles", default=",".join(STYLES))
    ap.add_argument("--steps", default=",".join(f"{s:g}" for s in STEPS))
    ap.add_argument("--gap-step", type=float, default=1.0, help="degrees a frame of the texture-gap turntables")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--plot", default=None, metavar="FILE.png")
    a = ap.parse_args(argv)
    meshes, styles = a.meshes.split(","), a.styles.split(",")
    steps = [float(s) for s in a.steps.split(",")]
    if a.frames < 2:
        raise SystemExit(f"--frames {a.frames}: expected 2 or more (the error is over frame pairs)")

    from dask.distributed import Client, LocalCluster

    os.environ["PYTHONPATH"] = os.pathsep.join([HERE] + [p for p in sys.path if p])
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=a.workers, threads_per_worker=1, processes=True, dashboard_address=None,
                           silence_logs=40)
    client = Client(cluster)
    try:
        warps = [client.submit(warping_case, m, s, st, mode, a.size, a.frames, pure=False)
                 for m in meshes for s in styles for st in steps for mode in MODES]
        gaps = [client.submit(gap_case, m, s, a.gap_step, a.size, a.frames, pure=False) for m in meshes for s in styles]
        table = dict(f.result() for f in warps)
        gap_table = dict(f.result() for f in gaps)
    finally:
        client.close()
        cluster.close()

    print(f"turntables, {a.size} px orthographic, {a.frames} frames; warping error = mean squared luminance "
          f"(0-255) per frame pair; ({time.perf_counter() - t0:.0f} s)")
    print("| mesh | style | deg/frame | " + " | ".join(MODES) + " | temporal / lit | independent / lit | paper / lit "
          f"| temporal / lit, object only | temporal / lit, {RIM_PX} px inside "
          "| temporal / lit, band moving with the silhouette | outline floor / lit "
          "| (temporal object share + outline floor) / lit |")
    print("|---|---|---|" + "---|" * (len(MODES) + 8))
    for m in meshes:
        for s in styles:
            for st in steps:
                e = {mode: mean_error(table, m, s, st, mode) for mode in MODES}
                lit = e["lit sphere"]
                part = [mean_error(table, m, s, st, "temporal", k) / mean_error(table, m, s, st, "lit sphere", k)
                        for k in (1, 2, 3)]
                floor = mean_error(table, m, s, st, "temporal", 4) / lit
                reach = floor + mean_error(table, m, s, st, "temporal", 5) / lit
                print(f"| {m} | {s} | {st:g} | " + " | ".join(f"{e[mode]:.1f}" for mode in MODES) +
                      f" | {e['temporal'] / lit:.2f} | {e['independent'] / lit:.2f} | {e['paper'] / lit:.2f} "
                      f"| {part[0]:.2f} | {part[1]:.2f} | {part[2]:.2f} | {floor:.2f} | {reach:.2f} |")
    print()
    print(f"texture gap closed per frame at {a.gap_step:g} degrees a frame: temporal frame, still of the same view")
    print("| mesh | style | temporal (mean, min) | still (mean) | largest still - temporal |")
    print("|---|---|---|---|---|")
    for m in meshes:
        for s in styles:
            r = np.array(gap_table[(m, s, a.gap_step)])
            print(f"| {m} | {s} | {r[:, 0].mean():.2f}, {r[:, 0].min():.2f} | {r[:, 1].mean():.2f} | "
                  f"{np.max(r[:, 1] - r[:, 0]):.2f} |")
    if a.plot:
        plot(a.plot, table, meshes, styles, steps)
        print(f"plot: {a.plot}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
