#!/usr/bin/env bash
# The main job: installs dependencies, builds (Release), runs the quick paper-style sweep
# (benchmarks/configs/quick.json) on built-in scenes and prints the planning table.
# Output lands in out/quick (runs.jsonl, sweep.json, report.md). Re-running resumes.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target warmstart
# --resume continues an interrupted run. Runs of another config (or of an older world generator)
# cannot be resumed: they are moved aside, never mixed in or deleted.
if ! ./build/apps/warmstart sweep benchmarks/configs/quick.json --out out/quick --jobs "$(nproc)" \
    --resume; then
  if [ -s out/quick/runs.jsonl ]; then
    stale="out/quick.stale-$(date -u +%Y%m%dT%H%M%SZ)"
    echo "main-job: out/quick holds runs of another config; moved to $stale" >&2
    mv out/quick "$stale"
    ./build/apps/warmstart sweep benchmarks/configs/quick.json --out out/quick --jobs "$(nproc)"
  else
    exit 1
  fi
fi
./build/apps/warmstart report out/quick --table planning -o out/quick/report.md
cat out/quick/report.md
