#!/usr/bin/env bash
# Bundles the queries' SIMD-parity tests (every width against the scalar kernels) for the
# device machine into .isa/ (ignored by git), so that the widths this machine lacks (AVX-512 on
# an AVX2-only build machine) run somewhere: the test binary of BUILD_DIR, the loader and every
# library it needs. (The plates' parity on a device is scaling_probe's parity mode, bundle.sh:
# the render tests read the seed assets' PNGs through OpenImageIO, whose libraries are too
# large to carry.) Then, from the device tool: run, carry [".isa"], command
# "bash .isa/isa_run.sh 2>&1".
#   bench/device/isa_bundle.sh [BUILD_DIR]
set -euo pipefail
cd "$(dirname "$0")/../.."
build=${1:-build}
rm -rf .isa && mkdir -p .isa/lib
for t in query; do
  strip -o .isa/clouds_tests_$t "$build/tests/clouds_tests_$t"
  ldd "$build/tests/clouds_tests_$t" | awk '/=>/ {print $3} /ld-linux/ {print $1}' |
    while read -r lib; do cp -L "$lib" .isa/lib/; done
done
tar -C .isa -cJf .isa/lib.tar.xz lib && rm -rf .isa/lib  # (the device tool carries 64 MiB)
git rev-parse --short HEAD > .isa/commit
cat > .isa/isa_run.sh <<'RUN'
#!/usr/bin/env bash
# On the device: the queries' parity tests.
cd "$(dirname "$0")"
tar -xJf lib.tar.xz
echo "$(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2), $(nproc) cores, $(grep -o -m1 'avx512[a-z]*' /proc/cpuinfo | sort -u | tr '\n' ' '); commit $(cat commit)"
export CLOUDS_CACHE_DIR=/tmp/isa-cache
for t in query; do
  ./lib/ld-linux-x86-64.so.2 --library-path lib ./clouds_tests_$t --gtest_filter='*Isa*:*Parity*:*Widths*' 2>&1 | grep -E "^\[ +(OK|FAILED|SKIPPED|PASSED) +\]|Failure|Skipped|tests ran"
done
RUN
chmod +x .isa/isa_run.sh
du -sh .isa
