#!/bin/bash
# The device run cut to about a minute, for a nearly spent device budget: parity of the two
# AVX-512 builds, one-thread scalar against both, and the 1..16 curve.
cd "$(dirname "$0")"
run() { local p=$1; shift; ./lib/ld-linux-x86-64.so.2 --library-path ./lib ./$p "$@"; }
nproc; grep -m1 'model name' /proc/cpuinfo
echo "== parity"; run probe_n512 16 1 auto parity | grep -v "not supported"
echo "== scalar 1 thread"; run probe_new 1 1 scalar reuse | grep threads
for r in 1 2; do echo -n "new  "; run probe_new 1 3 avx512 reuse | grep threads; echo -n "n512 "; run probe_n512 1 3 avx512 reuse | grep threads; done
echo "== curve new"; run probe_new 1,2,4,8,12,16 3 avx512 reuse | grep threads
echo "== done"
