#!/usr/bin/env bash
# Writes the meshes our own code generates into data/meshes/ (deterministic: no randomness).
#   torus_knot.obj: the (2, 3) torus knot (a trefoil), 256 steps along the curve, 24 around the tube
# Run after building (bash scripts/build.sh):  bash data/scripts/make_meshes.sh
set -euo pipefail
cd "$(dirname "$0")/../.."
BUILD_DIR=${BUILD_DIR:-build}
"$BUILD_DIR/modules/mesh/mesh_generate" torus_knot data/meshes/torus_knot.obj 2 3 256 24
