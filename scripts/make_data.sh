#!/usr/bin/env bash
# Regenerates the bundled procedural style spheres in data/styles/ with make_style
# (modules/procedural). Same seeds, same bytes. Usage: bash scripts/make_data.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD_DIR=${1:-${BUILD_DIR:-build}}
MAKE_STYLE=$BUILD_DIR/apps/make_style/make_style
if [[ ! -x $MAKE_STYLE ]]; then
  cmake -S . -B "$BUILD_DIR" -G Ninja -DSS_BUILD_PYTHON=OFF >/dev/null
  cmake --build "$BUILD_DIR" --target make_style -j2
fi
mkdir -p data/styles
# The demo's style: pencil hatching, cross-hatched darks, a drawn outline just outside the rim.
"$MAKE_STYLE" --kind hatching --outline --seed 1 --out data/styles/pencil_hatching.json
"$MAKE_STYLE" --kind watercolor --seed 2 --out data/styles/watercolor_wash.json
"$MAKE_STYLE" --kind stipple --seed 3 --out data/styles/ink_stipple.json
"$MAKE_STYLE" --kind grain --shading toon --toon_levels 3 --outline --seed 4 --out data/styles/toon_grain_outlined.json
echo "make_data: wrote $(ls data/styles | wc -l) files in data/styles"
