#!/usr/bin/env bash
# Makes the READMEs' pictures from the bundled data with the built apps:
#   docs/images/hero.png  the README's: a real pencil drawing, its calibration, the bunny and the
#                         torus knot rendered in it (the default mode);
#   docs/images/demo.png  the synthesis README's: a bundled style sphere, the lit sphere, the
#                         paper's search and the default mode on the bunny.
# Usage: bash docs/make_figures.sh   (BUILD_DIR=build by default; needs matplotlib)
set -euo pipefail
cd "$(dirname "$0")/.."
B="${BUILD_DIR:-build}/apps"
calibrate="$B/sphere_calibrate/sphere_calibrate"
render="$B/analogy_render/analogy_render"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

drawing=data/drawings/abredvik_pencil.png
"$calibrate" "$drawing" --out "$tmp/pencil.json" --overlay "$tmp/overlay.png"
"$render" --style "$tmp/pencil.json" --mesh data/meshes/bunny.obj --out "$tmp/bunny.png"
"$render" --style "$tmp/pencil.json" --mesh data/meshes/torus_knot.obj --out "$tmp/knot.png"
# The overlay is cropped to the fitted outline and a quarter of its radius around it; the bunny to
# its object, band and a margin in the default 800 px frame.
bunny_box=80,110,700,730
box="$(/usr/bin/python3 -c '
import json, sys
e = json.load(open(sys.argv[1]))["ellipse"]
r = 1.25 * e["a"]
print(",".join(str(round(v)) for v in (e["cx"] - r, e["cy"] - r, e["cx"] + r, e["cy"] + r)))
' "$tmp/pencil.json")"
/usr/bin/python3 docs/make_figure.py docs/images/hero.png --width 4.2 \
  "a pencil drawing (abredvik, MIT)=$drawing" \
  "sphere_calibrate --overlay=$tmp/overlay.png@$box" \
  "analogy_render: the bunny=$tmp/bunny.png@$bunny_box" \
  "and the torus knot=$tmp/knot.png"

style=data/styles/pencil_hatching.json
"$render" --style "$style" --mesh data/meshes/bunny.obj --out "$tmp/envmap.png" --search envmap
"$render" --style "$style" --mesh data/meshes/bunny.obj --out "$tmp/paper.png" --preset paper
"$render" --style "$style" --mesh data/meshes/bunny.obj --out "$tmp/coherent.png"
/usr/bin/python3 docs/make_figure.py docs/images/demo.png \
  "style sphere=data/styles/pencil_hatching.png" \
  "lit sphere (envmap)=$tmp/envmap.png@$bunny_box" \
  "Style Spheres (--preset paper)=$tmp/paper.png@$bunny_box" \
  "coherent (the default, beyond the paper)=$tmp/coherent.png@$bunny_box"
echo "wrote docs/images/hero.png and docs/images/demo.png"
