#!/usr/bin/env bash
# libclouds set-up: install what is missing (Debian 12), build, then either render the
# default plate ("plate") or run the test suite ("test").
#   tools/setup.sh plate   -> out/plate.exr, out/plate.png, out/textures/
#   tools/setup.sh test    -> ctest over the whole suite
#   tools/setup.sh fuzz    -> tests/fuzz/run.sh: every libFuzzer target for a bounded time
set -euo pipefail
cd "$(dirname "$0")/.."

mode="${1:-plate}"
build="${BUILD_DIR:-build}"
jobs="${JOBS:-$(nproc)}"

packages=(build-essential cmake pkg-config libglm-dev libopenexr-dev libopenimageio-dev openimageio-tools
  libtbb-dev libembree-dev libgtest-dev libbenchmark-dev libxsimd-dev libhwy-dev nlohmann-json3-dev libcli11-dev
  libepoxy-dev libegl-mesa0 libgl1-mesa-dri  # these three: the GLSL port, headless on Mesa's llvmpipe
  libopenvdb-dev libboost-dev libopenvdb-tools python3-openvdb)  # cloudvdb, and OpenVDB's own tools in its test
# the farm test (tests/farm) runs a one-node Slurm; the Python module's tests (tests/python)
# build it in a venv of Debian's Python (not in a sanitizer build: a plain Python cannot load
# an instrumented library), and its wheel from the main build's objects (ccache)
[ "$mode" = test ] && packages+=(slurmctld slurmd slurm-client munge python3-dev python3-venv ccache)
# the fuzz targets: clang with libFuzzer and its sanitizer runtimes, llvm-symbolizer for their stacks
[ "$mode" = fuzz ] && packages+=(clang libclang-rt-dev llvm)
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "setup: installing ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo="sudo"
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq "${missing[@]}" >/dev/null
fi

# (their own clang build in build-fuzz, FUZZ_* in the environment: tests/fuzz/run.sh)
[ "$mode" = fuzz ] && exec tests/fuzz/run.sh

python_args=()
if [ "$mode" = test ] && [[ "${CMAKE_ARGS:-}" != *CLOUDS_SANITIZE* ]]; then
  # The module's Python: a venv under the build folder with what the module, its wheel and its
  # tests need from PyPI (the python3 on PATH may be another Python, without numpy).
  python=/usr/bin/python3
  [ -x "$python" ] || python=python3
  [ -x "$build/venv/bin/python" ] || { mkdir -p "$build"; "$python" -m venv "$build/venv"; }
  "$build/venv/bin/python" -m pip install -q numpy nanobind scikit-build-core pytest
  python_args=(-DCLOUDS_BUILD_PYTHON=ON "-DPython_EXECUTABLE=$(cd "$build" && pwd)/venv/bin/python")
  command -v ccache >/dev/null && python_args+=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
fi
cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Release "${python_args[@]}" ${CMAKE_ARGS:-} >/dev/null
if [ "$mode" = plate ]; then
  cmake --build "$build" -j"$jobs" --target cloudrender noisebake  # the plate needs only the two apps
else
  cmake --build "$build" -j"$jobs"
fi

case "$mode" in
  plate)
    mkdir -p out
    "$build/apps/noisebake/noisebake" --out out/textures --preview
    "$build/apps/cloudrender/cloudrender" -o out/plate.exr --preview out/plate.png
    echo "setup: wrote out/plate.exr and out/plate.png"
    ;;
  test)
    ctest --test-dir "$build" --output-on-failure -j"$jobs" ${CTEST_ARGS:-}
    ;;
  *)
    echo "usage: tools/setup.sh plate|test|fuzz" >&2
    exit 2
    ;;
esac
