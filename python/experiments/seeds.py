#!/usr/bin/python3
"""The texture gap and tone of coherent-mode variants averaged over seeds, as beyond_eval measures
one seed (synth README, "Beyond the paper"). The greedy scan-line search is chaotic: one seed's
figure moves by +-0.1 to 0.3 per style with the drawing's noise, so compare variants here.

For each style and seed s (--first, then the next --seeds - 1): the atlas and the truth are drawn
with seed s, the floor with s + 1 (so seed 1 is beyond_eval's and beyond_test's drawing);
gap = (lit - variant) / (lit - floor) on the texture-statistics distance in the object, tone =
the variant's tone error / the lit sphere's. Prints per variant the mean over styles of the
per-style means over seeds (and each style's mean, spread and tone).

  PYTHONPATH=build/python /usr/bin/python3 python/experiments/seeds.py --scene sphere --seeds 4 \\
      --variant "" --variant "rim_anchor=0"
"""
import argparse
import os
import sys

import numpy as np

import stylespheres as ss

REPO = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
STYLES = ["grain", "hatching", "stipple", "watercolor", "outlined"]


def parse_variant(text):
    """'window=5,tone_weight=0.5,coherence=off' -> {'window': 5, 'tone_weight': 0.5, 'coherence':
    False}: SynthOptions fields; ints, floats, on/off/true/false, else the text (names). A field
    whose value is a name (inner_contours: off, on, auto) keeps the text as it is."""
    fields = {}
    defaults = ss.SynthOptions()
    for item in filter(None, (t.strip() for t in text.split(","))):
        name, sep, value = item.partition("=")
        if not sep:
            raise SystemExit(f"--variant {text!r}: {item!r} is not field=value")
        if isinstance(getattr(defaults, name, None), str):
            fields[name] = value
            continue
        flag = {"on": True, "true": True, "off": False, "false": False}.get(value.lower())
        if flag is not None:
            fields[name] = flag
            continue
        try:
            fields[name] = int(value)
        except ValueError:
            try:
                fields[name] = float(value)
            except ValueError:
                fields[name] = value
    try:
        ss.SynthOptions(**fields)  # refuses unknown fields and bad values, naming them
    except (ValueError, TypeError) as e:
        raise SystemExit(f"--variant {text!r}: {str(e).splitlines()[0]}") from None
    return fields


def scene(name):
    """(G-buffer, atlas size, atlas margin) of beyond_eval's scenes and beyond_test's."""
    t = ss.procedural.TargetOptions()
    if name == "sphere":  # beyond_eval's: 800 px, radius 250 from the 256 px atlas (2.25x)
        return ss.procedural.analytic_target(t), 256, 16
    if name == "torus":
        t.shape, t.rotation = "torus", (60.0, 0.0, 20.0)
        return ss.procedural.analytic_target(t), 256, 16
    if name == "s320":  # beyond_test's: 320 px, radius 125 from a 128 px atlas (2.25x)
        t.width = t.height = 320
        t.radius = 125
        return ss.procedural.analytic_target(t), 128, 8
    if name in ("bunny", "bunny400"):  # beyond_eval --mesh data/meshes/bunny.obj [--size 400]
        size = 800 if name == "bunny" else 400
        return ss.render(os.path.join(REPO, "data", "meshes", "bunny.obj"), ss.Camera(width=size, height=size),
                         band=10), 256, 16
    raise SystemExit(f"--scene {name!r}: expected sphere, torus, s320, bunny or bunny400")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="sphere")
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--first", type=int, default=1, help="the first seed (then first + 1, ...)")
    ap.add_argument("--styles", default=",".join(STYLES))
    ap.add_argument("--variant", action="append", help="SynthOptions fields, 'a=1,b=2'; '' = the defaults")
    a = ap.parse_args(argv)
    if a.seeds < 1 or a.seeds > 64:
        raise SystemExit(f"--seeds {a.seeds}: expected 1 to 64")
    if a.first < 1 or a.first > 10000:
        raise SystemExit(f"--first {a.first}: expected 1 to 10000")
    styles = a.styles.split(",")
    for s in styles:
        if s not in STYLES:
            raise SystemExit(f"--styles: {s!r} is not one of {', '.join(STYLES)}")
    variants = [parse_variant(v) for v in (a.variant or [""])]
    gb, atlas_size, margin = scene(a.scene)
    compare = ss.metrics.compare
    results = {}  # (variant index, style) -> [(gap, tone ratio)] over seeds
    for style in styles:
        for seed in range(a.first, a.first + a.seeds):
            so = ss.procedural.StyleOptions.defaults(style)
            so.seed = seed
            atlas = ss.procedural.make_atlas(so, atlas_size, margin)
            truth = np.asarray(ss.procedural.draw(gb, so))
            fo = ss.procedural.StyleOptions.defaults(style)
            fo.seed = seed + 1
            floor = compare(np.asarray(ss.procedural.draw(gb, fo)), truth, gb).object.band_energy_distance
            lit = compare(np.asarray(ss.synthesize(atlas, gb, ss.SynthOptions(search="envmap")).rgb), truth, gb)
            for i, v in enumerate(variants):
                s = compare(np.asarray(ss.synthesize(atlas, gb, ss.SynthOptions(**v)).rgb), truth, gb)
                gap = (lit.object.band_energy_distance - s.object.band_energy_distance) / (
                    lit.object.band_energy_distance - floor)
                results.setdefault((i, style), []).append((gap, s.object.tone_error / lit.object.tone_error))
    print(f"scene {a.scene}, seeds {a.first}-{a.first + a.seeds - 1}, styles {', '.join(styles)}")
    for i, v in enumerate(variants):
        per = [np.array(results[(i, s)]) for s in styles]
        gap = np.mean([p[:, 0].mean() for p in per])
        tone = np.mean([p[:, 1].mean() for p in per])
        detail = "  ".join(f"{s} {p[:, 0].mean():.3f}+-{p[:, 0].std():.2f} / {p[:, 1].mean():.3f}"
                           for s, p in zip(styles, per))
        name = ",".join(f"{k}={val}" for k, val in v.items()) or "defaults"
        print(f"{name:<28} gap {gap:.3f} tone {tone:.3f} | {detail}")


if __name__ == "__main__":
    main(sys.argv[1:])
