#!/usr/bin/python3
"""Puts pictures side by side, each with its label above it, for the READMEs.

Usage: make_figure.py OUT.png [--width INCHES] [--columns N] LABEL=IMAGE[@X0,Y0,X1,Y1] [LABEL=IMAGE ...]

Every panel is shown at the same size; @X0,Y0,X1,Y1 crops a panel's image to that box (pixels)
first. --width is each panel's width in inches at 100 dpi (default 3.4); --columns lays the panels
out in rows of N (default: one row). docs/make_figures.sh and docs/make_drawings.sh make the
READMEs' pictures with it.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.image as mpimg  # noqa: E402


def panel(spec):
    label, sep, rest = spec.partition("=")
    if not sep or not label or not rest:
        raise ValueError(f"panel {spec!r}: expected LABEL=IMAGE[@X0,Y0,X1,Y1]")
    path, _, box = rest.partition("@")
    img = mpimg.imread(path)
    if box:
        x0, y0, x1, y1 = (int(round(float(v))) for v in box.split(","))
        h, w = img.shape[:2]
        x0, y0, x1, y1 = max(0, x0), max(0, y0), min(w, x1), min(h, y1)
        if x1 <= x0 or y1 <= y0:
            raise ValueError(f"panel {spec!r}: the box is empty inside a {w}x{h} image")
        img = img[y0:y1, x0:x1]
    return label, img


def main(argv):
    args = argv[1:]
    width, columns = 3.4, 0
    while len(args) >= 3 and args[1] in ("--width", "--columns"):
        if args[1] == "--width":
            width = float(args[2])
        else:
            columns = int(args[2])
        del args[1:3]
    if len(args) < 2:
        sys.stderr.write(__doc__)
        return 2
    out, panels = args[0], [panel(p) for p in args[1:]]
    cols = columns if columns > 0 else len(panels)
    rows = (len(panels) + cols - 1) // cols
    fig, axes = plt.subplots(rows, cols, figsize=(cols * width, rows * (width + 0.3)), squeeze=False)
    for ax in axes.flat:
        ax.axis("off")
    for ax, (label, img) in zip(axes.flat, panels):
        ax.imshow(img, interpolation="lanczos")
        ax.set_title(label, fontsize=10)
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
