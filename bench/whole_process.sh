#!/usr/bin/env bash
# The whole process as a user runs it, against the render alone: cloudrender's own stages
# (textures, render, EXR write, from its summary line) and the wall clock, on the built-in
# default plate, its one-frame preset and a seed-asset scene, with a warm texture cache (the
# first, cold run is shown apart). Each run is made twice, as users run it (the EXR written band by band while the
# plate renders) and with --write-after (written after the render: its render figure is the
# render alone, the ratio's denominator, and its write the whole write). Then noisebake's shape
# and detail bake with its writing.
#   bench/whole_process.sh [BUILD_DIR] [RUNS]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-5}
render=$build/apps/cloudrender/cloudrender
bake=$build/apps/noisebake/noisebake
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
export CLOUDS_CACHE_DIR=$out/cache
echo "commit $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
printf "%-28s %-5s %-8s %9s %9s %9s %9s %13s\n" scene cache mode textures render write wall "wall/alone"
alone=0
row() {
  local scene=$1 cache=$2 mode=$3; shift 3
  local t0 t1 line extra=()
  [ "$mode" = after ] && extra=(--write-after)
  t0=$(date +%s.%N)
  line=$("$render" "$@" "${extra[@]}" -q -o "$out/p.exr")
  t1=$(date +%s.%N)
  local tex ren wr wall
  ren=$(sed -n 's/.* in \([0-9.]*\) s render.*/\1/p' <<<"$line")
  tex=$(sed -n 's/.* + \([0-9.]*\) s textures.*/\1/p' <<<"$line")
  wr=$(sed -n 's/.* + \([0-9.]*\) s write.*/\1/p' <<<"$line")
  wall=$(echo "$t1 - $t0" | bc -l)
  [ "$mode" = after ] && alone=$ren
  printf "%-28s %-5s %-8s %9.3f %9.3f %9.3f %9.3f %12.2fx\n" "$scene" "$cache" "$mode" "$tex" "$ren" "$wr" "$wall" \
    "$(echo "$wall / $alone" | bc -l)"
}
# the built-in default (8 frames), its view in one frame (the shader's, scenes/presets/), and a
# seed-asset scene (one frame)
for scene in default scenes/presets/single-frame.json tests/gpu/scenes/below.json; do
  args=()
  [ "$scene" = default ] || args=("$scene" --width 1920 --height 1080)
  rm -rf "$CLOUDS_CACHE_DIR"
  row "$scene" cold after "${args[@]}"
  for r in $(seq "$runs"); do
    row "$scene" warm after "${args[@]}"
    row "$scene" warm streamed "${args[@]}"
  done
done
echo "noisebake --only shape,detail (bake and write):"
for r in $(seq 3); do
  rm -rf "$out/nb"
  t0=$(date +%s.%N); "$bake" --out "$out/nb" --only shape,detail --quiet; t1=$(date +%s.%N)
  printf "  %.3f s wall, %s written\n" "$(echo "$t1 - $t0" | bc -l)" "$(du -sh "$out/nb" | cut -f1)"
done
