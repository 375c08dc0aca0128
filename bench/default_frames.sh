#!/usr/bin/env bash
# How many jittered frames the built-in default needs: the default view (cloudrender with no
# scene file) rendered with 1, 2, 4, 8 and 16 blue-noise frames against a 64-frame render of
# the same view, RMSE and largest difference of the premultiplied RGBA (oiiotool --diff), and
# the render time of each. The 64-frame reference carries noise of its own, about 1/8 of one
# frame's: the RMSE of 16 frames is near that floor.
#   bench/default_frames.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
render=$build/apps/cloudrender/cloudrender
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
echo "commit $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //'), $(nproc) cores, load $(cut -d' ' -f1 /proc/loadavg)"
seconds() { sed -n 's/.* in \([0-9.]*\) s render.*/\1/p'; }
ref=$("$render" --frames 64 --aovs rgba -q -o "$out/ref.exr" | seconds)
printf "%-7s %9s %9s %9s\n" frames render RMSE max
printf "%-7s %9s %9s %9s\n" 64 "$ref" - -
for f in 1 2 4 8 16; do
  t=$("$render" --frames "$f" --aovs rgba -q -o "$out/f.exr" | seconds)
  diff=$(oiiotool "$out/f.exr" --ch R,G,B,A "$out/ref.exr" --ch R,G,B,A --diff 2>&1 || true)
  rms=$(sed -n 's/.*RMS error = \([0-9.e+-]*\).*/\1/p' <<<"$diff")
  max=$(sed -n 's/.*Max error  = \([0-9.e+-]*\).*/\1/p' <<<"$diff")
  printf "%-7s %9s %9s %9s\n" "$f" "$t" "$rms" "$max"
done
