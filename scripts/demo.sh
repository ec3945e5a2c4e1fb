#!/usr/bin/env bash
# The README's first command: installs, builds, and renders a bundled mesh in a bundled style.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
mkdir -p out/demo
./build/apps/analogy_render/analogy_render \
  --style data/styles/pencil_hatching.json \
  --mesh data/meshes/bunny.obj \
  --out out/demo/bunny.png --stats out/demo/bunny_stats.json
echo "demo: wrote $(pwd)/out/demo/bunny.png"
