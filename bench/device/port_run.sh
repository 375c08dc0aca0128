#!/bin/bash
# The GPU port suite on the device machine's GPU (bench/device/port_bundle.sh builds .gpuport/):
# the suite at the CI size (its correct frames are what tests/gpu/frames keeps), at 960x540 and
# at 1920x1080, each scene's correct port and every variant judged by cloudcheck's rules; then
# the default plate's timings, the GLSL port on the GPU against cloudrender on the 16 cores.
# $OUT/results.tar.gz holds the TSV tables and the CI-size half-float frames.
cd "$(dirname "$0")"
ret=${OUT:-/tmp}
out=/tmp/gpuport-out
rm -rf "$out"; mkdir -p "$out" work
tar xzf pack.tar.gz -C work
run() { local p=$1; shift; ./work/lib/ld-linux-x86-64.so.2 --library-path ./work/lib ./work/bin/$p "$@"; }
nvidia=/usr/local/nvidia/share/glvnd/egl_vendor.d/10_nvidia.json
[ -f $nvidia ] && export __EGL_VENDOR_LIBRARY_FILENAMES=$nvidia
nvidia-smi --query-gpu=name,driver_version --format=csv,noheader 2>&1 | head -2
nproc; grep -m1 'model name' /proc/cpuinfo
export CLOUDS_PORT_SUITE_SCENES=$PWD/scenes
echo "== EGL"
CLOUDGPU_EGL_DEBUG=1 run cloudgpu scenes/below.json --width 64 --height 36 -o /tmp/probe.exr || { echo "no GL: stop"; exit 1; }
for size in 240x135 960x540 1920x1080; do
  echo "== suite $size"
  mkdir -p "$out/$size"
  # (timeout runs programs, not shell functions: the loader line is spelled out)
  CLOUDS_PORT_SUITE_SIZE=$size CLOUDS_PORT_SUITE_OUT="$out/$size" timeout 200 \
    ./work/lib/ld-linux-x86-64.so.2 --library-path ./work/lib ./work/bin/clouds_tests_gpu \
    --gtest_filter='Scenes/*' 2>&1 | grep -E '^\[ +(OK|FAILED) |Failure|Expected|Which is|: the correct|--bug' | head -60
done
echo "== timings, default scene 1920x1080 (ds 2) and 960x540 at downsample 1, 128 steps"
for args in "" "--width 960 --height 540 --downsample 1"; do
  for r in 1 2 3; do run cloudgpu $args -o /tmp/g.exr; done
  for r in 1 2 3; do run cloudrender $args -q -o /tmp/c.exr; done
  run cloudcheck /tmp/c.exr /tmp/g.exr --no-flip | tail -3
done
rm -f "$out"/960x540/*.exr "$out"/1920x1080/*.exr
tar czf "$ret/results.tar.gz" -C "$out" .
echo "== done"
