#!/usr/bin/env bash
# VDB export of the default scene at 50 m and 25 m voxels (docs/VDB.md): wall time, file size,
# active voxels and peak resident memory, with the commit and the CPU.
#   bench/vdb_export.sh [BUILD_DIR]
set -euo pipefail
build="${1:-build}"
out="$(mktemp -d)"
trap 'rm -rf "$out"' EXIT
echo "commit $(git rev-parse --short HEAD), $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs), $(nproc) cores"
for m in 50 25; do
  /usr/bin/time -f "peak RSS %M KiB, wall %e s" "$build/apps/cloudvdb/cloudvdb" -o "$out/clouds-$m.vdb" --voxel-size "$m" 2>&1
  /usr/bin/time -f "with --light: peak RSS %M KiB, wall %e s" "$build/apps/cloudvdb/cloudvdb" -o "$out/light-$m.vdb" --voxel-size "$m" --light 2>&1
done
