#!/usr/bin/env bash
# The pictures of the README and docs/, made anew into docs/images/ from the tree as it is:
#   - six plates: the built-in default, the terrain (scenes/terrain.json) and the views of
#     scenes/gallery/ (sunset, inside and above the layer, overcast), rendered at their 1080p
#     and shown at 560x315;
#   - docs/LOOK.md's before and after of the default plate, and its grain at 100 %;
#   - the default plate's sample-count AOV (samples.Y: density evaluations per pixel, as the
#     thesis' figure 39), false-coloured with its scale;
#   - cloudcheck's heat maps of the GLSL port (cloudgpu on this machine's GL, llvmpipe where
#     there is no GPU) against the reference: the correct port beside one with a porting mistake;
#   - the time-against-error plot of bench_accuracy (320x180, the quick sweep: a few minutes).
#   tools/gallery.sh [BUILD_DIR]        (BUILD_DIR, else $BUILD_DIR, else build)
# Needs what tools/setup.sh installs (oiiotool among it) and Python 3 with matplotlib
# (pip install matplotlib, or apt-get install python3-matplotlib).
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-${BUILD_DIR:-build}}
jobs=${JOBS:-$(nproc)}
images=docs/images
thumb=560x315

need() { command -v "$1" >/dev/null || { echo "gallery: $1 is missing ($2)" >&2; exit 1; }; }
need oiiotool "apt-get install openimageio-tools"
need python3 "apt-get install python3"
python3 -c 'import matplotlib' 2>/dev/null ||
  { echo "gallery: Python's matplotlib is missing (pip install matplotlib, or apt-get install python3-matplotlib)" >&2; exit 1; }

[ -f "$build/CMakeCache.txt" ] || cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build "$build" -j"$jobs" --target cloudrender cloudcheck cloudgpu bench_accuracy >/dev/null
render=$build/apps/cloudrender/cloudrender
check=$build/apps/cloudcheck/cloudcheck
gpu=$build/apps/cloudgpu/cloudgpu
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
mkdir -p "$images"
echo "gallery: commit $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | sed 's/^ //')"

# A picture is written beside its place and renamed over it, so that a failed step leaves the
# gallery as it was.
publish() { mv -f "$1" "$images/$2"; echo "gallery: $images/$2 ($(( $(stat -c %s "$images/$2") / 1024 )) KiB)"; }

# plates: NAME then cloudrender's arguments
plate() {
  local name=$1; shift
  "$render" "$@" -q -o "$work/$name.exr" --preview "$work/$name.png" >/dev/null
  oiiotool --nosoftwareattrib "$work/$name.png" --resize "$thumb" -o "$work/$name.small.png"
  publish "$work/$name.small.png" "$name.png"
}
plate default
plate terrain scenes/terrain.json
for scene in sunset inside above overcast; do plate "$scene" "scenes/gallery/$scene.json"; done

# docs/LOOK.md: the built-in default before it became a sky of cumulus (the view the tests and
# benchmarks keep, one frame), shown beside default.png, and the jitter grain at 100 %: one frame (the shader's,
# scenes/presets/single-frame.json) against the default's 8
echo '{"camera": {"rotation_deg": [-18, 77.9, 0]}, "weather": {"seed": 23}}' > "$work/before.json"
plate look-before "$work/before.json"
"$render" scenes/presets/single-frame.json -q -o "$work/one.exr" --preview "$work/one.png" >/dev/null
crop=480x270+1290+370  # the sunlit top of the cloud on the right, where one frame speckles most
oiiotool --nosoftwareattrib "$work/one.png" --cut "$crop" "$work/default.png" --cut "$crop" --mosaic:pad=12 2x1 \
  -o "$work/look-grain.png"
publish "$work/look-grain.png" look-grain.png

# the sample-count AOV of the default plate (one frame: the counts themselves)
"$render" -q --frames 1 --aovs rgba,samples -o "$work/samples.exr" >/dev/null
# (OpenImageIO reads a UINT channel normalised by 2^32 - 1: scaled back to the counts)
oiiotool "$work/samples.exr" --ch samples.Y --mulc 4294967295 -d float -o "$work/samples.tif"
python3 tools/gallery_figures.py samples "$work/samples.tif" "$work/samples.png"
publish "$work/samples.png" samples.png

# cloudcheck's heat maps: the GLSL port, correct and with a porting mistake, from above the
# layer (the seed-asset scene of the port suite), where the mistake shows on every cloud
scene=tests/gpu/scenes/above.json
size=(--width 480 --height 270)
"$gpu" "$scene" "${size[@]}" -q -o "$work/port.exr"
"$gpu" "$scene" "${size[@]}" -q --bug powder-sign -o "$work/port-bug.exr"
# the verdict line; exit 1 and 2 (warn, fail) are verdicts, 3 is bad input
verdict() { local rc=0; "$check" "$scene" "${size[@]}" "$1" -q --heatmap "$2" || rc=$?; [ "$rc" -le 2 ]; }
ok=$(verdict "$work/port.exr" "$work/heat-ok.png")
bug=$(verdict "$work/port-bug.exr" "$work/heat-bug.png")
echo "gallery: correct port: $ok"
echo "gallery: powder-sign: $bug"
oiiotool --nosoftwareattrib "$work/heat-ok.png" "$work/heat-bug.png" --mosaic:pad=12 2x1 -o "$work/heatmaps.png"
# (the error of a plate is noise at every scale: 96 colours keep the log ramp and a third of the bytes)
python3 tools/gallery_figures.py shrink "$work/heatmaps.png" --colors 96
publish "$work/heatmaps.png" port-heatmaps.png

# the time-against-error plot: the quick sweep, with the presets marked
"$build/bench/bench_accuracy" --quick --runs 1 --refcheck 0 --out "$work/accuracy" \
  --preset scenes/presets/convergent-fast.json --preset scenes/presets/convergent-quarter.json >/dev/null
python3 bench/accuracy_plot.py "$work/accuracy/accuracy.csv" "$work/pareto.png" --summary >/dev/null
python3 tools/gallery_figures.py shrink "$work/pareto.png"
publish "$work/pareto.png" pareto.png
