#!/bin/bash
# Device probe: AVX-512 1 vs 2 registers, SIMD ratio, 16-thread scaling curve.
cd "$(dirname "$0")"
run() { local p=$1; shift; ./lib/ld-linux-x86-64.so.2 --library-path ./lib ./$p "$@"; }
nproc; grep -m1 'model name' /proc/cpuinfo; grep -o -m1 'avx512[a-z]*' /proc/cpuinfo | sort -u | tr '\n' ' '; echo
echo "== parity"; run probe_new 16 1 auto parity; run probe_n512 16 1 auto parity
echo "== scalar 1 thread"; run probe_new 1 3 scalar reuse | grep threads
echo "== avx2 1 thread"; run probe_new 1 3 avx2 reuse | grep threads
echo "== interleaved 1 thread new / n512"
for r in 1 2 3; do echo -n "new  "; run probe_new 1 3 avx512 reuse | grep threads; echo -n "n512 "; run probe_n512 1 3 avx512 reuse | grep threads; done
echo "== interleaved 16 threads new / n512"
for r in 1 2 3; do echo -n "new  "; run probe_new 16 7 avx512 reuse | grep threads; echo -n "n512 "; run probe_n512 16 7 avx512 reuse | grep threads; done
echo "== curve new"; run probe_new 1,2,4,8,12,16 5 avx512 reuse
echo "== curve n512"; run probe_n512 1,2,4,8,12,16 5 avx512 reuse | grep threads
echo "== scalar 16"; run probe_new 16 3 scalar reuse | grep threads
echo "== terrain"; run probe_new 1,16 3 avx512 terrain
echo "== calibrate"; run probe_new 1,16 1 avx512 calibrate | grep calibrate
echo "== done"
