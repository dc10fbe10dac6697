#!/usr/bin/env bash
# Makes the shipped NEO model, models/neo-poles.pt, with a held-out protocol (models/README.md):
#
#   world seeds of scene 1 (poles)   use
#   101..180  train                  expert flights the network learns from
#   181..200  validation             early stopping (best epoch) and model selection
#   1..20     test                   the sweeps' seeds: reported once, after selection
#
#   1. dataset  960 multistart-expert flights over train seeds 101..180 -> data/poles-train
#   2. dataset  240 expert flights over validation seeds 181..200       -> data/poles-val
#   3. train    the shipped configuration with training seeds 1, 2, 3, validated per world on
#               data/poles-val                            -> models/seeds/neo-poles-seed{1,2,3}.pt
#   4. select   a solves sweep on validation worlds 181..188 (benchmarks/configs/
#               neural-seeds-val.json): iteration change of each seed's model against Baseline;
#               the model with the median change (not the best) is copied to models/neo-poles.pt
#
# The test-set spread of the three seeds is measured by scripts/reproduce-paper.sh (step
# "seeds", benchmarks/configs/neural-seeds-test.json), after this selection.
#
#   5. sizes    two more network sizes (slim, wide), same data and command, and their solves on
#               the validation worlds under the timing protocol -> models/sizes/ (ships nothing;
#               reports/paper/summary.md draws the size / iterations / time trade-off from it)
#
#   scripts/train-neo.sh [--from STEP]     STEP: dataset | train | select | sizes (default: dataset)
#
# About 13 min for the datasets, 9 min per model and 1 min for the selection on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."
BIN="${WARMSTART_BIN:-./build/apps/warmstart}"
FROM=dataset
if [ "${1:-}" = "--from" ]; then FROM="${2:?--from needs a step}"; fi
case "$FROM" in dataset|train|select|sizes) ;; *) echo "train-neo: unknown step '$FROM'" >&2; exit 2 ;; esac
after() {  # whether step $1 runs
  case "$FROM:$1" in
    dataset:*) return 0 ;;
    train:train|train:select|train:sizes|select:select|sizes:sizes) return 0 ;;
    *) return 1 ;;
  esac
}

if after dataset; then
  "$BIN" dataset --scene poles --seed 101 --world-seeds 80 --flights 960 --jobs 2 \
    --out data/poles-train
  "$BIN" dataset --scene poles --seed 181 --world-seeds 20 --flights 240 --first-run-seed 5000 \
    --jobs 2 --out data/poles-val
fi

if after train; then
  mkdir -p models/seeds
  for seed in 1 2 3; do
    "$BIN" train --data data/poles-train --val-data data/poles-val \
      --out "models/seeds/neo-poles-seed$seed.pt" --epochs 100 --batch 64 --lr 2e-3 \
      --lr-schedule cosine --seed "$seed" --mirror | tee "models/seeds/train-seed$seed.log"
  done
fi

if after select; then
  rm -rf out/neural-seeds-val
  "$BIN" sweep benchmarks/configs/neural-seeds-val.json --out out/neural-seeds-val --jobs 2
  "$BIN" report out/neural-seeds-val --table solves --format json -o models/seeds/validation.json
  "$BIN" report out/neural-seeds-val --table solves -o models/seeds/validation.md
  MEDIAN=$(python3 - <<'EOF'
import json
cells = json.load(open("models/seeds/validation.json"))["solves"]["cells"]
change = {c["planner"]: c["iterations_vs_reference"]["relative_change"]
          for c in cells if c["scene"] == "poles" and c["planner"].startswith("NEO-seed")}
ranked = sorted(change, key=lambda p: change[p])
for p in ranked:
    print(f"{p}: {100 * change[p]:+.1f}% iterations vs Baseline on validation", file=__import__("sys").stderr)
print(ranked[len(ranked) // 2].removeprefix("NEO-seed"))
EOF
)
  echo "train-neo: median model on validation: seed $MEDIAN"
  cp "models/seeds/neo-poles-seed$MEDIAN.pt" models/neo-poles.pt
  cp "models/seeds/neo-poles-seed$MEDIAN.json" models/neo-poles.json
fi

# The network-size study (issue 17): two more architectures trained by the same command on the
# same data (slim: about a quarter of the default's parameters, wide: about four times), solved
# on the validation worlds' problems under the timing protocol (one pinned CPU, so --jobs 1).
# It measures what a network's size buys in iterations and costs in time; it ships nothing.
if after sizes; then
  mkdir -p models/sizes
  "$BIN" train --data data/poles-train --val-data data/poles-val \
    --out models/sizes/neo-poles-slim.pt --epochs 100 --batch 64 --lr 2e-3 \
    --lr-schedule cosine --seed 1 --mirror \
    --model '{"encoder_channels":[4,8,16],"depth_features":16,"inertial_layers":[32,16,16],"head_hidden":[32,64,64]}' \
    | tee models/sizes/train-slim.log
  "$BIN" train --data data/poles-train --val-data data/poles-val \
    --out models/sizes/neo-poles-wide.pt --epochs 100 --batch 64 --lr 2e-3 \
    --lr-schedule cosine --seed 1 --mirror \
    --model '{"encoder_channels":[16,32,64],"depth_features":32,"inertial_layers":[48,32,32],"head_hidden":[64,128,128]}' \
    | tee models/sizes/train-wide.log
  rm -rf out/neural-sizes-val
  "$BIN" sweep benchmarks/configs/neural-sizes-val.json --out out/neural-sizes-val --jobs 1
  "$BIN" report out/neural-sizes-val --table solves --format json -o models/sizes/validation.json
  "$BIN" report out/neural-sizes-val --table solves -o models/sizes/validation.md
fi
