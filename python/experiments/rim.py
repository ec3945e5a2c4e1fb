#!/usr/bin/python3
"""The rim measure: what the silhouette pass copies into the band around a model when the drawn
sphere sits on something (python/experiments/README.md, "The rim measure").

For each style and seed s, the atlas is the style drawn on the sphere with seed s and, for each
variant but "none", surroundings drawn around it (ss.procedural.SurroundOptions: a cast shadow, the
table's edge, a backdrop); the truth is the style drawn on the target with seed s and has none,
the floor the same with seed s + 1, lit the lit sphere (no band). In the band:

  darkening   = ss.metrics darkening of the output against the truth (luminance levels): a copied
                shadow shows here; "ratio" is a variant's over the same style's without surroundings;
  band score  = (lit - output) / (lit - floor) on the band's texture-statistics distance (0 = the
                lit sphere's band, the paper alone; 1 = as close as another hand); "tone score" the
                same on the band's tone error.

"copied" rows run the same atlas with its surroundings forgotten (every angle taken as clean): what
the pass did before it read the classification.

  PYTHONPATH=build/python /usr/bin/python3 python/experiments/rim.py --scene sphere --seeds 2
"""
import argparse
import sys

import numpy as np

import stylespheres as ss
import seeds as seeds_mod

STYLES = ["grain", "hatching", "stipple", "watercolor", "outlined"]
VARIANTS = {
    "none": {},
    "shadow": {"shadow": 0.8},
    "table": {"table_edge": 0.8},
    "backdrop": {"backdrop": 0.45, "table_edge": 0.6},
    "all": {"shadow": 0.8, "table_edge": 0.8, "backdrop": 0.45},
}


def measure(out, truth, floor_scores, lit_scores, gb):
    s = ss.metrics.compare(out, truth, gb).band
    def gap(m):
        span = getattr(lit_scores, m) - getattr(floor_scores, m)
        return (getattr(lit_scores, m) - getattr(s, m)) / span if abs(span) > 1e-9 else float("nan")
    return s.darkening, gap("band_energy_distance"), gap("tone_error")


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--scene", default="sphere", help="a scene of seeds.py: sphere, torus, s320, bunny, bunny400")
    ap.add_argument("--seeds", type=int, default=2)
    ap.add_argument("--first", type=int, default=1)
    ap.add_argument("--styles", default=",".join(STYLES))
    ap.add_argument("--variants", default=",".join(VARIANTS))
    ap.add_argument("--options", default="", help="SynthOptions fields, 'a=1,b=2' (as seeds.py --variant)")
    ap.add_argument("--no-copied", action="store_true", help="skip the runs with the surroundings forgotten")
    a = ap.parse_args(argv)
    styles, variants = a.styles.split(","), a.variants.split(",")
    for v in variants:
        if v not in VARIANTS:
            raise SystemExit(f"--variants: {v!r} is not one of {', '.join(VARIANTS)}")
    if "none" not in variants:
        variants.insert(0, "none")
    options = ss.SynthOptions(**seeds_mod.parse_variant(a.options))
    gb, atlas_size, margin = seeds_mod.scene(a.scene)
    rows = {}  # (style, variant, copied) -> [(darkening, band score, tone score)] over seeds
    for style in styles:
        for seed in range(a.first, a.first + a.seeds):
            so = ss.procedural.StyleOptions.defaults(style, seed=seed)
            truth = np.asarray(ss.procedural.draw(gb, so))
            floor = np.asarray(ss.procedural.draw(gb, ss.procedural.StyleOptions.defaults(style, seed=seed + 1)))
            plain = ss.procedural.make_atlas(so, atlas_size, margin)
            lit = ss.synthesize(plain, gb, ss.SynthOptions(search="envmap"))
            floor_s, lit_s = ss.metrics.compare(floor, truth, gb).band, ss.metrics.compare(lit, truth, gb).band
            for v in variants:
                atlas = plain if v == "none" else ss.procedural.make_atlas(
                    so, atlas_size, margin, surroundings=ss.procedural.SurroundOptions(**VARIANTS[v]))
                out = ss.synthesize(atlas, gb, options)
                rows.setdefault((style, v, False), []).append(measure(out, truth, floor_s, lit_s, gb))
                if v != "none" and not a.no_copied:
                    atlas.surroundings = []
                    out = ss.synthesize(atlas, gb, options)
                    rows.setdefault((style, v, True), []).append(measure(out, truth, floor_s, lit_s, gb))
    print(f"scene {a.scene}, seeds {a.first}-{a.first + a.seeds - 1}, options {a.options or 'defaults'}")
    print(f"{'style':<11} {'variant':<16} {'darkening':>9} {'ratio':>6} {'band score':>10} {'tone score':>10}")
    for style in styles:
        base = np.mean([r[0] for r in rows[(style, "none", False)]])
        for v in variants:
            for copied in (False, True):
                if (style, v, copied) not in rows:
                    continue
                m = np.mean(np.array(rows[(style, v, copied)]), axis=0)
                name = v + (" (copied)" if copied else "")
                print(f"{style:<11} {name:<16} {m[0]:9.3f} {m[0] / base:6.2f} {m[1]:10.3f} {m[2]:10.3f}")


if __name__ == "__main__":
    main(sys.argv[1:])
