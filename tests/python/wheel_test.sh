#!/usr/bin/env bash
# Build the wheel as `pip install .` does (scikit-build-core, pyproject.toml), install it into
# a scratch folder, and run an outside program against it there.
#   wheel_test.sh PYTHON SOURCE_DIR WORK_DIR CXX
set -euo pipefail
python="$1"; src="$2"; work="$3"; cxx="$4"
rm -rf "$work/dist" "$work/site"
mkdir -p "$work"
# No build isolation: the build's own nanobind and scikit-build-core (tools/setup.sh installs
# them), so that the test needs no network. ccache, where there is one, makes the wheel's
# libclouds the cached objects of the main build: with its compiler by the same name (not
# Python's, which scikit-build-core would take) and its generator (Make), since ccache hashes
# both the compiler's name and the -MT target names, which Ninja spells otherwise. JOBS
# bounds the compilers. (--config-settings in full: Debian 12's pip 23.0 has no -C for it.)
launcher=(--config-settings "cmake.define.CMAKE_CXX_COMPILER=$cxx")
command -v ccache >/dev/null && launcher+=(--config-settings cmake.define.CMAKE_CXX_COMPILER_LAUNCHER=ccache)
export CMAKE_GENERATOR="${CMAKE_GENERATOR:-Unix Makefiles}"
export CMAKE_BUILD_PARALLEL_LEVEL="${JOBS:-$(nproc)}"
"$python" -m pip wheel --quiet --no-build-isolation --no-deps -w "$work/dist" \
  --config-settings build-dir="$work/build" "${launcher[@]}" "$src"
"$python" -m pip install --quiet --no-deps --target "$work/site" "$work/dist"/libclouds-*.whl
# from a folder of its own, so that nothing of the source or build tree is importable
mkdir -p "$work/run"
cd "$work/run"
PYTHONPATH="$work/site" "$python" "$src/tests/python/consumer/render_and_query.py" "$work/site"
