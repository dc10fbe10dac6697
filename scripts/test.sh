#!/usr/bin/env bash
# Installs dependencies, builds (Release), installs the Python package, runs the whole test
# suite, fuzzes the input parsers briefly, then builds and runs the out-of-tree plugin example
# against the installed package.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)"
bash scripts/install-python-package.sh build
ctest --test-dir build --output-on-failure -j"$(nproc)"
# The input parsers under libFuzzer (clang-14, ASan + UBSan), 20 s per target (docs/reliability.md).
WARMSTART_FUZZ_SEED=1 bash scripts/fuzz.sh 20
bash scripts/check-plugin-example.sh build
# Distributed sweeps: a 4-task Slurm array on a local single-node cluster equals one process.
if [ "$(id -u)" -eq 0 ]; then
  bash scripts/check-slurm-sweep.sh build/apps/warmstart
else
  echo "check-slurm-sweep: skipped (starting the Slurm daemons needs root)"
fi
