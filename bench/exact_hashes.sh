#!/usr/bin/env bash
# Hashes analogy_render's outputs (the image and the source map) over a spread of the coherent
# mode's options, paths and thread counts (and the paper preset's, which shares the window's
# set-up), one line a run, so that two binaries' tables can be diffed: an exact speed-up leaves
# every line as it is.
#
#   bench/exact_hashes.sh build/apps/analogy_render/analogy_render > after.txt
#   diff before.txt after.txt
#
# Each run: "<hash of the image> <hash of the source map> <SS_SYNTH_SIMD> <flags>". The paths:
# the CPU's best (avx512 where it has it), avx2 and the portable kernels (scalar).
set -euo pipefail

app=${1:?usage: exact_hashes.sh ANALOGY_RENDER [SIZE]}
size=${2:-200}
root=$(cd "$(dirname "$0")/.." && pwd)
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

pencil="--style $root/data/styles/pencil_hatching.json"
bunny="--mesh $root/data/meshes/bunny.obj --width $size --height $size"
knot="--mesh $root/data/meshes/torus_knot.obj --width $size --height $size"

# path | flags
runs=(
  "best|$pencil $bunny"
  "best|--style $root/data/styles/ink_stipple.json $bunny"
  "best|--style $root/data/styles/watercolor_wash.json $bunny"
  "best|--style $root/data/styles/toon_grain_outlined.json $bunny"
  "best|--style $root/data/styles/toon_grain_outlined.json $knot"
  "best|$pencil $knot"
  "best|$pencil $bunny --patch 3"
  "best|$pencil $bunny --patch 7"
  "best|$pencil $bunny --patch 9"
  "best|$pencil $bunny --patch 1"
  "best|$pencil $bunny --window 1"
  "best|$pencil $bunny --window 5"
  "best|$pencil $bunny --window 5 --patch 3"
  "best|$pencil $bunny --window 5 --patch 7"
  "best|$pencil $bunny --passes 2"
  "best|$pencil $bunny --passes 2 --window 5"
  "best|$pencil $bunny --tone-weight 0"
  "best|$pencil $bunny --tone-weight 2"
  "best|$pencil $bunny --tone-feedback 0"
  "best|$pencil $bunny --tone-feedback 6 --feedback-radius 1"
  "best|$pencil $bunny --feedback-radius 5 --feedback-sigma 3"
  "best|$pencil $bunny --tone-balance 0"
  "best|$pencil $bunny --tone-balance 0 --tone-feedback 0"
  "best|$pencil $bunny --coherence off"
  "best|$pencil $bunny --coherence-factor 1"
  "best|$pencil $bunny --coherence-factor 0.3"
  "best|$pencil $bunny --position-weight 0.5"
  "best|$pencil $bunny --rim-anchor 0"
  "best|$pencil $bunny --rim-anchor 3"
  "best|$pencil $bunny --band-guide 0"
  "best|$pencil $bunny --tone-shift 0.3"
  "best|$pencil $bunny --tone-shift 1"
  "best|$pencil $bunny --shift-speed 0.2"
  "best|$pencil $bunny --shift-speed 0"
  "best|$pencil $bunny --tone-inset 0.9 --inset 0.9"
  "best|$pencil $bunny --weighting uniform"
  "best|$pencil $bunny --sigma 2"
  "best|$pencil $bunny --tone-sigma 3"
  "best|$pencil $bunny --inner-contours off"
  "best|$pencil $bunny --silhouette off"
  "best|$pencil $bunny --threads 2"
  "best|$pencil $bunny --threads 3 --patch 7"
  "best|$pencil $bunny --width 320 --height 320 --fill 1"
  "best|$pencil $bunny --width 60 --height 60"
  "avx2|$pencil $bunny"
  "avx2|$pencil $bunny --patch 3"
  "avx2|$pencil $bunny --patch 9 --window 5"
  "avx2|$pencil $bunny --passes 2"
  "avx2|$pencil $bunny --tone-shift 0.3 --position-weight 0.2"
  "avx2|$pencil $bunny --threads 2"
  "avx2|--style $root/data/styles/ink_stipple.json $knot"
  "scalar|$pencil $bunny"
  "scalar|$pencil $bunny --patch 3"
  "scalar|$pencil $bunny --patch 7 --window 5"
  "scalar|$pencil $bunny --passes 2"
  "scalar|$pencil $bunny --tone-shift 0.3"
  "scalar|$pencil $bunny --coherence off --tone-balance 0"
  "scalar|$pencil $bunny --threads 2"
  "best|$pencil $bunny --frames 3 --orbit 12"
  "best|$pencil $bunny --frames 3 --orbit 12 --temporal-factor 1"
  "best|$pencil $bunny --frames 3 --orbit 12 --temporal-weight 1 --temporal-drift 3"
  "best|--style $root/data/styles/toon_grain_outlined.json $knot --frames 3 --orbit 20"
  "avx2|$pencil $bunny --frames 3 --orbit 12 --threads 2"
  "scalar|$pencil $bunny --frames 3 --orbit 12 --patch 3"
  "best|$pencil $bunny --preset paper"
  "scalar|$pencil $bunny --preset paper --threads 2"
)

hash_files() { cat "$@" | sha1sum | cut -c1-16; }

for run in "${runs[@]}"; do
  path=${run%%|*}
  flags=${run#*|}
  rm -rf "$work"/*
  env_simd=()
  [[ $path != best ]] && env_simd=(SS_SYNTH_SIMD="$path")
  # shellcheck disable=SC2086
  if [[ $flags == *--frames* ]]; then
    env "${env_simd[@]}" "$app" $flags --out "$work/f_%02d.png" --dump "$work/d_%02d" > /dev/null 2>&1 \
      || { echo "exact_hashes: this run failed: $path $flags" >&2; exit 1; }
    images=$(hash_files "$work"/f_*.png)
    sources=$(hash_files "$work"/d_*/source.png)
  else
    env "${env_simd[@]}" "$app" $flags --out "$work/out.png" --dump "$work/d" > /dev/null 2>&1 \
      || { echo "exact_hashes: this run failed: $path $flags" >&2; exit 1; }
    images=$(hash_files "$work/out.png")
    sources=$(hash_files "$work/d/source.png")
  fi
  echo "$images $sources $path ${flags//$root\//}"
done
