#!/usr/bin/env bash
# The main job: installs dependencies, builds (Release), runs the quick paper-style sweep
# (benchmarks/configs/quick.json) on built-in scenes and prints the planning table.
# Output lands in out/quick (runs.jsonl, sweep.json, report.md). Re-running resumes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target warmstart
./build/apps/warmstart sweep benchmarks/configs/quick.json --out out/quick --jobs "$(nproc)" --resume
./build/apps/warmstart report out/quick --table planning -o out/quick/report.md
cat out/quick/report.md
