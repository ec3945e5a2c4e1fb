#!/usr/bin/python3
"""Puts a style sphere beside renders made from it, for the README.

Usage: make_figure.py OUT.png ATLAS.png LABEL=RENDER.png [LABEL=RENDER.png ...]
Every panel is shown at the same size, with its label above it.
"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import matplotlib.image as mpimg  # noqa: E402


def main(argv):
    if len(argv) < 4:
        sys.stderr.write(__doc__)
        return 2
    out, atlas_path, panels = argv[1], argv[2], argv[3:]
    images = [("style sphere", mpimg.imread(atlas_path))]
    for p in panels:
        label, _, path = p.partition("=")
        images.append((label, mpimg.imread(path)))
    fig, axes = plt.subplots(1, len(images), figsize=(len(images) * 3.4, 3.7))
    for ax, (label, img) in zip(axes, images):
        ax.imshow(img, interpolation="lanczos")
        ax.set_title(label, fontsize=10)
        ax.axis("off")
    fig.tight_layout()
    fig.savefig(out, dpi=100)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
