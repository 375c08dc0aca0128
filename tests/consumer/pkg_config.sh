#!/usr/bin/env bash
# Install the built libclouds into a scratch prefix, then build the consumer (main.cpp) with
# nothing but `pkg-config --cflags --libs libclouds` against it, and run it.
set -euo pipefail
build="$1"; src="$2"; work="$3"
rm -rf "$work"
cmake --install "$build" --prefix "$work/prefix" >/dev/null
pc=$(find "$work/prefix" -name libclouds.pc -path '*/pkgconfig/*' | head -n1)
export PKG_CONFIG_PATH="$(dirname "$pc")"
mkdir -p "$work/bin"
# shellcheck disable=SC2046  # pkg-config's flags are words
c++ -std=c++20 -O1 -o "$work/bin/consumer" "$src/main.cpp" $(pkg-config --cflags --libs libclouds)
LD_LIBRARY_PATH="$(pkg-config --variable=libdir libclouds):${LD_LIBRARY_PATH:-}" "$work/bin/consumer"
