#!/usr/bin/env bash
# Makes docs/images/drawings.png: real drawings of spheres that sit on something (a cast shadow, a
# table's edge, a backdrop), each as a row: the calibration's overlay with its reading of what
# lies around the sphere (calib/README.md), the bunny drawn as before that reading (every angle
# copied, the flat paper colour, no inner contours), the bunny as drawn now (clean angles only, the
# drawing's own paper), and the torus knot (inner contours where one tube passes another).
# The drawings are read in place from DRAWN (default: ../shared/data/drawn beside the checkout);
# without it, the bundled pencil drawing alone. Nothing of theirs is copied into the repository.
# Usage: bash docs/make_drawings.sh   (BUILD_DIR=build by default; needs matplotlib)
set -euo pipefail
cd "$(dirname "$0")/.."
B="${BUILD_DIR:-build}/apps"
calibrate="$B/sphere_calibrate/sphere_calibrate"
render="$B/analogy_render/analogy_render"
drawn="${DRAWN:-$(cd .. && pwd)/shared/data/drawn}"
tmp="$(mktemp -d)"
trap 'rm -rf "$tmp"' EXIT

names=(abredvik_chalk_brownpaper.jpg abredvik_marker_orange.jpg abredvik_pencil.png stylit_paper_coloredpencil.jpg
       abredvik_comic_ink.jpg abredvik_flat_cartoon.png)
panels=()
for name in "${names[@]}"; do
  drawing="$drawn/$name"
  if [ ! -f "$drawing" ]; then
    [ "$name" = abredvik_pencil.png ] && drawing=data/drawings/abredvik_pencil.png || continue
  fi
  stem="${name%.*}"
  "$calibrate" "$drawing" --out "$tmp/$stem.json" --overlay "$tmp/${stem}_overlay.png" > /dev/null
  # Before: the atlas without its reading of the surroundings, as calibrations were.
  /usr/bin/python3 -c '
import json, sys
j = json.load(open(sys.argv[1]))
j.pop("surroundings", None)
j.pop("paper_sample", None)
json.dump(j, open(sys.argv[2], "w"))
' "$tmp/$stem.json" "$tmp/${stem}_before.json"
  "$render" --style "$tmp/${stem}_before.json" --mesh data/meshes/bunny.obj --width 400 --height 400 \
      --background paper-flat --inner-contours off --out "$tmp/${stem}_bunny_before.png"
  "$render" --style "$tmp/$stem.json" --mesh data/meshes/bunny.obj --width 400 --height 400 \
      --out "$tmp/${stem}_bunny.png"
  "$render" --style "$tmp/$stem.json" --mesh data/meshes/torus_knot.obj --width 400 --height 400 \
      --elevation 30 --out "$tmp/${stem}_knot.png"
  box="$(/usr/bin/python3 -c '
import json, sys
e = json.load(open(sys.argv[1]))["ellipse"]
r = 1.45 * e["a"]
print(",".join(str(round(v)) for v in (e["cx"] - r, e["cy"] - r, e["cx"] + r, e["cy"] + r)))
' "$tmp/$stem.json")"
  short="${stem#abredvik_}"
  short="${short#stylit_paper_}"
  panels+=("$short: what lies around=$tmp/${stem}_overlay.png@$box"
           "before: every angle copied=$tmp/${stem}_bunny_before.png@40,55,350,365"
           "now: clean angles, its paper=$tmp/${stem}_bunny.png@40,55,350,365"
           "inner contours=$tmp/${stem}_knot.png")
done
/usr/bin/python3 docs/make_figure.py docs/images/drawings.png --width 2.6 --columns 4 "${panels[@]}"
echo "wrote docs/images/drawings.png"
