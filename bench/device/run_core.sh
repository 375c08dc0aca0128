#!/bin/bash
# The device run (bench/device/bundle.sh puts it in .probe/): parity of AVX-512 at one and two
# registers, the one-thread SIMD ratio, the 1..16 curve, the terrain view and the host's own
# ceiling, in about two minutes. "run_core.sh tiny" keeps parity, the ratio and the curve, in
# about a minute, for a nearly spent device budget.
cd "$(dirname "$0")"
run() { local p=$1; shift; ./lib/ld-linux-x86-64.so.2 --library-path ./lib ./$p "$@"; }
tiny=0; [ "${1:-}" = tiny ] && tiny=1
nproc; grep -m1 'model name' /proc/cpuinfo; grep -o -m1 'avx512[a-z]*' /proc/cpuinfo | sort -u | tr '\n' ' '; echo
echo "== parity"; [ $tiny = 1 ] || run probe_new 16 1 auto parity; run probe_n512 16 1 auto parity
echo "== scalar 1 thread"; run probe_new 1 $((tiny ? 1 : 3)) scalar reuse | grep threads
[ $tiny = 1 ] || { echo "== avx2 1 thread"; run probe_new 1 3 avx2 reuse | grep threads; }
echo "== interleaved 1 thread new / n512"
for r in $(seq $((tiny ? 2 : 3))); do echo -n "new  "; run probe_new 1 3 avx512 reuse | grep threads; echo -n "n512 "; run probe_n512 1 3 avx512 reuse | grep threads; done
if [ $tiny = 1 ]; then
  echo "== curve new"; run probe_new 1,2,4,8,12,16 3 avx512 reuse | grep threads
  echo "== done"; exit 0
fi
echo "== interleaved 16 threads new / n512"
for r in 1 2 3; do echo -n "new  "; run probe_new 16 7 avx512 reuse | grep threads; echo -n "n512 "; run probe_n512 16 7 avx512 reuse | grep threads; done
echo "== curve new"; run probe_new 1,2,4,8,12,16 5 avx512 reuse
echo "== curve n512"; run probe_n512 1,2,4,8,12,16 5 avx512 reuse | grep threads
echo "== scalar 16"; run probe_new 16 3 scalar reuse | grep threads
echo "== terrain"; run probe_new 1,16 3 avx512 terrain
echo "== calibrate"; run probe_new 1,16 1 avx512 calibrate | grep calibrate
echo "== done"
