#!/usr/bin/env bash
# The main job: installs dependencies, builds (Release), runs the quick paper-style sweep
# (benchmarks/configs/quick.json) on built-in scenes and prints a headline table (every scene
# pooled, one row per planner: scripts/headline_table.py), then the paths of the full per-scene
# planning table and of the HTML report. Output lands in out/quick (runs.jsonl, sweep.json,
# report.md, report.json, report.html). Re-running resumes.
#
# Environment: PYTHON, the interpreter for the Python scripts (default: python3, or
# /usr/bin/python3 when python3 on PATH lacks Debian's python3-plotly and -pandas, which
# scripts/html_report.py needs).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$(nproc)" --target warmstart
# `import warmstart` from Debian's python3 (docs/python.md).
bash scripts/install-python-package.sh build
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
PYTHON_SET_BY_USER="${PYTHON:+1}"
PYTHON="${PYTHON:-python3}"
if [ -z "${PYTHON_SET_BY_USER:-}" ] && ! "$PYTHON" -c 'import plotly, pandas' 2>/dev/null &&
   [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import plotly, pandas' 2>/dev/null; then
  PYTHON=/usr/bin/python3  # e.g. a pyenv python3 first on PATH without Debian's plotly
fi
./build/apps/warmstart report out/quick --table planning -o out/quick/report.md
./build/apps/warmstart report out/quick --table planning --format json -o out/quick/report.json
"$PYTHON" scripts/html_report.py out/quick -o out/quick/report.html \
    --warmstart ./build/apps/warmstart
"$PYTHON" scripts/headline_table.py out/quick/report.json
echo
echo "Full per-scene table: out/quick/report.md"
echo "HTML report: out/quick/report.html"
