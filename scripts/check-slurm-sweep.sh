#!/usr/bin/env bash
# Starts a single-node Slurm cluster on localhost, runs a small sweep as a 4-task job array
# (one shard per task), merges the shards and checks that the result equals a single-process
# run of the same config, apart from wall-clock fields. Needs root (it starts the daemons).
set -euo pipefail
cd "$(dirname "$0")/.."
binary=$(realpath "${1:-build/apps/warmstart}")
config=benchmarks/configs/ci/slurm-small.json
work=$(mktemp -d)
cleanup() { bash scripts/slurm/local-cluster.sh stop >/dev/null 2>&1 || true; rm -rf "$work"; }
trap cleanup EXIT

bash scripts/slurm/local-cluster.sh start
(cd "$work" && sbatch --wait --array=0-3 "$OLDPWD/scripts/slurm/sweep.sbatch" \
    "$OLDPWD/$config" "$work/array" "$binary") >/dev/null
"$binary" sweep "$config" --out "$work/single" 2>/dev/null
python3 - "$work" <<'PY'
import json, sys, glob
work = sys.argv[1]
def strip(value):
    if isinstance(value, dict):
        return {k: strip(v) for k, v in value.items() if not k.endswith("_ms")}
    if isinstance(value, list):
        return [strip(v) for v in value]
    return value
def runs(pattern):
    out = {}
    for path in sorted(glob.glob(pattern)):
        for line in open(path):
            record = json.loads(line)
            key = record["key"]
            assert key not in out, f"{key} recorded twice"
            out[key] = strip(record)
    return out
array = runs(f"{work}/array/shard-*/runs.jsonl")
single = runs(f"{work}/single/runs.jsonl")
shards = len(glob.glob(f"{work}/array/shard-*/runs.jsonl"))
assert shards == 4, f"expected 4 shard directories, found {shards}"
assert array.keys() == single.keys(), "the shards do not cover the sweep exactly"
different = [k for k in single if array[k] != single[k]]
assert not different, f"{len(different)} runs differ between the array and the single run"
print(f"slurm check: {len(single)} runs from a 4-task array equal the single-process sweep")
PY
"$binary" report "$work"/array/shard-* >/dev/null
