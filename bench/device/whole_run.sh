#!/usr/bin/env bash
# On the device (bench/device/whole_bundle.sh made .wp/): the built-in default plate, before and
# after, RLE and uncompressed, on 2 cores and on all, warm texture cache; each line is
# cloudrender's summary and the wall clock.
set -uo pipefail
cd "$(dirname "$0")"
tar -xJf lib.tar.xz
echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), $(nproc) cores; before $(cat before/commit), after $(cat after/commit)"
export CLOUDS_CACHE_DIR=/tmp/wp-cache
./lib/ld-linux-x86-64.so.2 --library-path after:lib after/cloudrender -q -o /tmp/warm.exr  # bakes the cache
all=$(nproc)
for cores in 0-1 "0-$((all - 1))"; do
  n=$([ "$cores" = 0-1 ] && echo 2 || echo "$all")  # (OpenEXR's pool counts the host's cores, not the mask)
  for rep in 1 2 3 4 5; do
    for side in before after; do
      for c in rle none; do
        t0=$EPOCHREALTIME
        line=$(taskset -c "$cores" ./lib/ld-linux-x86-64.so.2 --library-path "$side:lib" "$side/cloudrender" \
          -q -o /tmp/p.exr --compression $c --threads "$n")
        t1=$EPOCHREALTIME
        printf "cores %-5s %-6s %-4s wall %.3f | %s\n" "$cores" "$side" "$c" "$(awk "BEGIN {print $t1 - $t0}")" \
          "$(sed 's/.*) in //; s/, [0-9.]* Mpx.*//' <<<"$line")"
      done
    done
  done
done
