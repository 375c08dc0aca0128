#!/usr/bin/env bash
# Bundles two cloudrender builds for the device machine into .wp/ (ignored by git), to time the
# whole process against the render on a quiet host, on 2 of its cores and on all of them:
#   bench/device/whole_bundle.sh BEFORE_BUILD AFTER_BUILD
# (each a build directory with apps/cloudrender/cloudrender; BEFORE_BUILD "-" times one build
# alone). Then, from the device tool:
# run, carry [".wp"], command "bash .wp/whole_run.sh 2>&1".
set -euo pipefail
cd "$(dirname "$0")/../.."
before=$1 after=$2
rm -rf .wp && mkdir -p .wp/lib .wp/before .wp/after
for side in before after; do
  build=${!side}
  [ "$build" = - ] && { rm -rf ".wp/$side"; continue; }
  strip -o .wp/$side/cloudrender "$build/apps/cloudrender/cloudrender"
  cp -L "$build"/libclouds/libclouds.so.* .wp/$side/ 2>/dev/null || cp -L "$(ldd "$build/apps/cloudrender/cloudrender" | awk '/libclouds/ {print $3}')" .wp/$side/
  git -C "$(dirname "$build")" rev-parse --short HEAD > .wp/$side/commit 2>/dev/null || echo unknown > .wp/$side/commit
done
# The loader and every other library ldd names (the device's own libc does not matter), packed.
ldd "$after/apps/cloudrender/cloudrender" | awk '/=>/ {print $3} /ld-linux/ {print $1}' | grep -v libclouds |
  while read -r lib; do cp -L "$lib" .wp/lib/; done
tar -C .wp -cJf .wp/lib.tar.xz lib && rm -rf .wp/lib
strip -o .wp/after/noisebake "$after/apps/noisebake/noisebake"
cp bench/device/whole_run.sh scenes/presets/single-frame.json .wp/
du -sh .wp
