#!/usr/bin/env bash
# Installs warmstart into a scratch prefix, builds examples/initializer-plugin against it with
# find_package(warmstart), and runs the plugin through the installed CLI.
set -euo pipefail
cd "$(dirname "$0")/.."
build_dir=${1:-build}
scratch=$(mktemp -d)
trap 'rm -rf "$scratch"' EXIT
cmake --install "$build_dir" --prefix "$scratch/prefix" >/dev/null
cmake -S examples/initializer-plugin -B "$scratch/plugin" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_PREFIX_PATH="$scratch/prefix" >/dev/null
cmake --build "$scratch/plugin" -j"$(nproc)" >/dev/null
plugin="$scratch/plugin/libclearance_bulge.so"
"$scratch/prefix/bin/warmstart" --plugin "$plugin" list | grep -q "clearance-bulge"
"$scratch/prefix/bin/warmstart" --plugin "$plugin" solve --problem examples/problems/poles.json \
    --initializer clearance-bulge
echo "plugin example: built against the installed package and ran"
