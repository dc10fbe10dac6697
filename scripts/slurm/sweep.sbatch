#!/usr/bin/env bash
# A warmstart sweep as a Slurm job array: one shard per array task.
#   sbatch --array=0-3 scripts/slurm/sweep.sbatch CONFIG OUT_DIR [WARMSTART_BINARY]
# Task i runs shard (i+1)/N into OUT_DIR/shard-(i+1) (N = the array's task count); afterwards
#   warmstart report OUT_DIR/shard-*
# merges them. Re-submitting the same array resumes every shard where it stopped.
#SBATCH --job-name=warmstart-sweep
#SBATCH --cpus-per-task=1
#SBATCH --output=slurm-%A_%a.out
set -euo pipefail
config=${1:?config file}
out=${2:?output directory}
binary=${3:-warmstart}
task=${SLURM_ARRAY_TASK_ID:?run as an array job}
count=${SLURM_ARRAY_TASK_COUNT:?run as an array job}
shard=$((task + 1))
exec "$binary" sweep "$config" --out "$out/shard-$shard" --shard "$shard/$count" --resume --jobs 1
