#!/usr/bin/env bash
# cloudrender against the GLSL port (cloudgpu) on Mesa llvmpipe, on the same scene and plate,
# interleaved in one run: the render alone (each program's own figure: cloudrender's tile
# render, cloudgpu's dispatches to glFinish) and the whole process as a user runs it (wall
# clock, textures, compile and EXR writing included).
#   bench/port_vs_llvmpipe.sh [BUILD_DIR] [RUNS]
# Scenes: the built-in default (1920x1080 at downsample 2: a 960x540 cloud image, 128 steps)
# and the seed-asset scene tests/gpu/scenes/below.json at 960x540, downsample 2.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
runs=${2:-3}
render=$build/apps/cloudrender/cloudrender
gpu=$build/apps/cloudgpu/cloudgpu
for exe in "$render" "$gpu"; do [ -x "$exe" ] || { echo "no $exe: build it first" >&2; exit 2; }; done
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "commit $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores"
# LIBGL_ALWAYS_SOFTWARE: llvmpipe even where a GPU driver is installed
export LIBGL_ALWAYS_SOFTWARE=1
wall() { local t0 t1; t0=$(date +%s.%N); "$@" > "$out/log" 2>&1; t1=$(date +%s.%N); echo "$t1 - $t0" | bc -l; }
printf "%-34s %-11s %10s %10s\n" scene program render_s whole_s
for scene in default tests/gpu/scenes/below.json; do
  args=()
  [ "$scene" = default ] || args=("$scene" --downsample 2)
  for r in $(seq "$runs"); do
    w=$(wall "$render" "${args[@]}" -q -o "$out/c.exr")
    s=$(sed -n "s/.* in \([0-9.]*\) s render.*/\1/p" "$out/log")
    printf "%-34s %-11s %10.3f %10.3f\n" "$scene" cloudrender "$s" "$w"
    w=$(wall "$gpu" "${args[@]}" -o "$out/g.exr")
    s=$(sed -n 's/.*: render \([0-9.]*\) s.*/\1/p' "$out/log")
    printf "%-34s %-11s %10.3f %10.3f\n" "$scene" "cloudgpu" "$s" "$w"
  done
  grep -o 'on llvmpipe[^[]*' "$out/log" | head -1
done
