#!/usr/bin/env bash
# On the device (bench/device/whole_bundle.sh made .wp/): the built-in default plate (8 frames)
# and its one-frame preset, with each build bundled (before, if there is one, and after), RLE,
# on 2 cores and on all, warm texture cache: as users run it (the EXR written while the plate
# renders) and with --write-after (its render figure is the render alone). Each line is
# cloudrender's summary and the wall clock. Then noisebake's shape and detail, bake and write.
set -uo pipefail
cd "$(dirname "$0")"
tar -xJf lib.tar.xz
sides=()
for side in before after; do [ -d "$side" ] && sides+=("$side"); done
echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), $(nproc) cores; ${sides[*]}: $(for s in "${sides[@]}"; do cat "$s/commit"; done | tr '\n' ' ')"
export CLOUDS_CACHE_DIR=/tmp/wp-cache
./lib/ld-linux-x86-64.so.2 --library-path after:lib after/cloudrender -q -o /tmp/warm.exr --frames 1  # bakes the cache
all=$(nproc)
for cores in 0-1 "0-$((all - 1))"; do
  n=$([ "$cores" = 0-1 ] && echo 2 || echo "$all")  # (OpenEXR's pool counts the host's cores, not the mask)
  for scene in default single-frame.json; do
    args=()
    [ "$scene" = default ] || args=("$scene")
    for rep in 1 2 3 4 5; do
      for side in "${sides[@]}"; do
        for mode in streamed after; do
          extra=()
          [ "$mode" = after ] && extra=(--write-after)
          t0=$EPOCHREALTIME
          line=$(taskset -c "$cores" ./lib/ld-linux-x86-64.so.2 --library-path "$side:lib" "$side/cloudrender" \
            "${args[@]}" "${extra[@]}" -q -o /tmp/p.exr --threads "$n")
          t1=$EPOCHREALTIME
          printf "cores %-5s %-18s %-6s %-8s wall %.3f | %s\n" "$cores" "$scene" "$side" "$mode" \
            "$(awk "BEGIN {print $t1 - $t0}")" "$(sed 's/.*) in //; s/, [0-9.]* Mpx.*//' <<<"$line")"
        done
      done
    done
  done
  for rep in 1 2 3; do
    rm -rf /tmp/nb
    t0=$EPOCHREALTIME
    taskset -c "$cores" ./lib/ld-linux-x86-64.so.2 --library-path after:lib after/noisebake --out /tmp/nb --only shape,detail --quiet
    t1=$EPOCHREALTIME
    printf "cores %-5s noisebake --only shape,detail wall %.3f\n" "$cores" "$(awk "BEGIN {print $t1 - $t0}")"
  done
done
