#!/usr/bin/env bash
# Bundles scaling_probe for the 16-core device machine into .probe/ (ignored by git): the probe
# built with AVX-512 at one register per varying value (the default, probe_new) and at two
# (probe_n512), the loader and the shared libraries it needs from this machine, and
# run_core.sh. Then, from the device tool: run, carry [".probe"],
# command "timeout 280 bash .probe/run_core.sh 2>&1" (or "run_core.sh tiny", about a minute).
set -euo pipefail
cd "$(dirname "$0")/../.."
for regs in 1 2; do
  dir=build-probe-r$regs
  cmake -S . -B $dir -DCMAKE_BUILD_TYPE=Release -DCLOUDS_BUILD_SCALING_PROBE=ON \
    -DCMAKE_CXX_FLAGS=-DCLOUDS_AVX512_REGISTERS=$regs >/dev/null
  cmake --build $dir -j"$(nproc)" --target scaling_probe
done
mkdir -p .probe/lib
strip -o .probe/probe_new build-probe-r1/bench/scaling_probe
strip -o .probe/probe_n512 build-probe-r2/bench/scaling_probe
# The loader and every library ldd names, so that the device's own (possibly older) libc does
# not matter.
ldd build-probe-r1/bench/scaling_probe | awk '/=>/ {print $3} /ld-linux/ {print $1}' |
  while read -r lib; do cp -L "$lib" .probe/lib/; done
cp bench/device/run_core.sh .probe/
du -sh .probe
