#!/usr/bin/env bash
# Regenerates the paper's results into reports/paper/ (see reports/paper/README.md).
#
#   scripts/reproduce-paper.sh [--quick] [--skip STEP[,STEP...]] [--jobs N]
#
# Steps (each timed; seconds per step and the total go to reports/paper/timing.md):
#   planning  sweep benchmarks/configs/paper-planning.json -> out/paper/planning; Markdown, LaTeX
#             and JSON tables (trajectory-cost metric "reference"; planning-paper-text.md: the
#             same flights with metric "paper-text")
#   noretry   sweep benchmarks/configs/paper-planning-noretry.json (Baseline and NEO with the
#             retry protocol off) -> out/paper/planning-noretry; tables planning-noretry.*
#   seeds     sweep benchmarks/configs/neural-seeds-test.json (the three training seeds' models
#             on the held-out test problems) -> out/paper/neural-seeds; tables neural-seeds.*
#   tracking  sweep benchmarks/configs/paper-tracking.json -> out/paper/tracking; tables
#   calibration  the paper's absolute numbers beside this project's, per flight profile: sweeps
#             paper-planning.json (Baseline and NEO only) and paper-tracking.json with
#             flight.profile "none" (the default, ideal vehicle) -> out/paper/calibration-ideal-
#             {planning,tracking}; report --table calibration over those and the paper-faithful
#             out/paper/planning and out/paper/tracking (so it needs the planning and tracking
#             sweeps) -> calibration.{md,json}; scripts/scene_difficulty.py (the scenes' geometry
#             beside the paper's worlds) -> scene-difficulty.{md,json}
#   cases     sweep benchmarks/configs/paper-cases.json -> out/paper/cases; tables
#   solves    sweep benchmarks/configs/neural-solves.json -> out/paper/neural-solves; tables (the
#             timing study, hot regime: its timing protocol pins the runs to CPU 0, so it runs
#             with --jobs 1); two more hot runs (Baseline, NEO, Previous) and three cold runs
#             (single shots, unpinned, --jobs N, 16 MiB of cache eviction before every solve),
#             each its own sweep -> out/paper/neural-solves-{hot-2,hot-3,cold-1,cold-2,cold-3};
#             pooled tables neural-solves-hot.* (runs 1-3) and neural-solves-cold.*
#   variance  sweep benchmarks/configs/variance-components.json (3 scenes x 10 worlds x 5 run
#             seeds, Baseline and NEO) -> out/paper/variance-components;
#             scripts/variance_components.py -> variance-components.{md,json}
#   figures   scripts/plot_report.py on the planning sweep, plus one traced NEO flight per scene
#   solvers   sweep benchmarks/configs/solver-sensitivity.json (Baseline, Geo, NEO, Previous
#             re-solving Baseline flights' problems under each solver of scripts/solver_variants.py)
#             -> out/paper/solver-sensitivity; scripts/solver_sensitivity.py writes
#             solver-sensitivity.{json,md} and figures/solver-sensitivity.png
#   summary   scripts/paper_summary.py: claim | paper | measured here | holds?; the time claim's
#             break-even, the solver-sensitivity verdicts, the calibration and scene-difficulty
#             summaries, and (from models/sizes/validation.json, scripts/train-neo.sh) the
#             network-size trade-off figure figures/neo-tradeoff.png
#
# Sweeps run with --resume: an interrupted run picks up where it stopped (and the step time then
# counts only the flights flown this time; timing.md says how many were already recorded).
#
# --quick  smoke test: the same steps on configs cut to 2 scenes x 2 world seeds (solves: at most
#          3 problems a flight), into out/paper-quick (wiped first) with the reports in a fresh
#          temporary directory (printed at the end), never into reports/paper/.
# --skip   leave steps out, e.g. --skip cases,solves; the step times of such a partial run go to
#          out/paper/logs/timing-partial.md, and reports/paper/timing.md keeps the last full run's
# --jobs   flights in parallel (default: $JOBS, else 2)
#
# Builds ./build (Release, target warmstart) when ./build/apps/warmstart is missing.
#
# Environment: JOBS (default 2); WARMSTART_BIN, a warmstart binary to use instead of
# ./build/apps/warmstart (then nothing is built); PYTHON, the interpreter for the Python scripts
# (default: python3, or /usr/bin/python3 when python3 on PATH lacks matplotlib).
set -euo pipefail
cd "$(dirname "$0")/.."
PYTHON_SET_BY_USER="${PYTHON:+1}"

QUICK=0
SKIP=","
JOBS="${JOBS:-2}"
while [ $# -gt 0 ]; do
  case "$1" in
    --quick) QUICK=1 ;;
    --skip) SKIP="${SKIP}${2:?--skip needs a list of steps},"; shift ;;
    --skip=*) SKIP="${SKIP}${1#--skip=}," ;;
    --jobs) JOBS="${2:?--jobs needs a number}"; shift ;;
    --jobs=*) JOBS="${1#--jobs=}" ;;
    -h|--help) sed -n '2,/^set -euo/p' "$0" | sed '$d'; exit 0 ;;
    *) echo "reproduce-paper: unknown argument '$1' (see --help)" >&2; exit 2 ;;
  esac
  shift
done
for step in $(echo "$SKIP" | tr ',' ' '); do
  case "$step" in
    planning|noretry|tracking|calibration|cases|solves|variance|seeds|figures|solvers|summary) ;;
    *) echo "reproduce-paper: --skip: unknown step '$step' (planning, noretry, tracking," \
            "calibration, cases, solves, variance, seeds, figures, solvers, summary)" >&2; exit 2 ;;
  esac
done
if ! [[ "$JOBS" =~ ^[1-9][0-9]*$ ]]; then
  echo "reproduce-paper: --jobs / JOBS must be a positive integer, got '$JOBS'" >&2
  exit 2
fi
skipped() { [[ "$SKIP" == *",$1,"* ]]; }

BIN="${WARMSTART_BIN:-./build/apps/warmstart}"
if [ -n "${WARMSTART_BIN:-}" ] && [ ! -x "$BIN" ]; then
  echo "reproduce-paper: WARMSTART_BIN=$BIN is not an executable" >&2
  exit 2
fi
PYTHON="${PYTHON:-python3}"
if [ -z "${PYTHON_SET_BY_USER:-}" ] && ! "$PYTHON" -c 'import matplotlib' 2>/dev/null &&
   [ -x /usr/bin/python3 ] && /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  PYTHON=/usr/bin/python3  # e.g. a pyenv python3 first on PATH without Debian's matplotlib
fi
PLANNING_CONFIG=benchmarks/configs/paper-planning.json
# The extra columns of the planning table (previous-solution warm start, NN-only), flown on the
# same scenes and seeds as a second sweep and merged into the one table.
PLANNING_EXTRA_CONFIG=benchmarks/configs/paper-planning-extra.json
NORETRY_CONFIG=benchmarks/configs/paper-planning-noretry.json
SEEDS_CONFIG=benchmarks/configs/neural-seeds-test.json
TRACKING_CONFIG=benchmarks/configs/paper-tracking.json
CASES_CONFIG=benchmarks/configs/paper-cases.json
SOLVES_CONFIG=benchmarks/configs/neural-solves.json
SOLVER_SENSITIVITY_CONFIG=benchmarks/configs/solver-sensitivity.json
VARIANCE_CONFIG=benchmarks/configs/variance-components.json
if [ "$QUICK" = 1 ]; then
  OUT=out/paper-quick
  REPORTS="$(mktemp -d "${TMPDIR:-/tmp}/warmstart-paper-quick.XXXXXX")"
  rm -rf "$OUT"
else
  OUT=out/paper
  REPORTS=reports/paper
fi
FIGURES="$REPORTS/figures"
LOGS="$OUT/logs"
# calibration_input_missing [now]: the first paper-faithful sweep the calibration step reads
# ($OUT/planning, $OUT/tracking) without a runs.jsonl; without "now", only among the skipped steps
# (a step that runs writes it).
calibration_input_missing() {
  local step
  for step in planning tracking; do
    if { skipped "$step" || [ "${1:-}" = now ]; } && [ ! -f "$OUT/$step/runs.jsonl" ]; then
      echo "$step"; return
    fi
  done
}
if ! skipped calibration && [ -n "$(calibration_input_missing)" ]; then
  MISSING=$(calibration_input_missing)
  echo "reproduce-paper: the calibration step reads the paper-faithful $MISSING sweep," \
       "$OUT/$MISSING/runs.jsonl, which does not exist, and --skip leaves out the $MISSING" \
       "step: run it, or --skip calibration too" >&2
  exit 2
fi
TIMING="$REPORTS/timing.md"
if [ "$SKIP" != "," ]; then
  TIMING="$LOGS/timing-partial.md"  # a partial run: the full run's timing.md stays as it is
fi
SUMMARY_TIMING="$REPORTS/timing.md"
[ -f "$SUMMARY_TIMING" ] || SUMMARY_TIMING="$TIMING"
mkdir -p "$REPORTS" "$LOGS" "$OUT/configs"

# ---- bookkeeping: step times, written to timing.md after every step --------------------------
STEP_NAMES=()
STEP_SECONDS=()
STEP_NOTES=()
START_ALL=$(date +%s.%N)
STARTED_AT="$(date -u +%Y-%m-%dT%H:%M:%SZ)"
COMMIT="$(git rev-parse --short HEAD 2>/dev/null || echo unknown)"
if [ -n "$(git status --porcelain --untracked-files=no 2>/dev/null)" ]; then
  COMMIT="$COMMIT (with uncommitted changes)"
fi
CPU_MODEL="$(sed -n 's/^model name[[:space:]]*: //p' /proc/cpuinfo | head -n1)"
CPU_MODEL="${CPU_MODEL:-unknown}"

seconds_since() { "$PYTHON" -c "import sys; print(f'{float(sys.argv[2]) - float(sys.argv[1]):.1f}')" \
  "$1" "$(date +%s.%N)"; }

write_timing() {
  local total
  total=$(seconds_since "$START_ALL")
  {
    echo "# Timing of scripts/reproduce-paper.sh"
    echo
    echo "- date: $STARTED_AT (UTC, start)"
    echo "- commit: $COMMIT"
    echo "- nproc: $(nproc)"
    echo "- CPU: $CPU_MODEL"
    echo "- jobs: $JOBS (flights in parallel)"
    if [ "$QUICK" = 1 ]; then echo "- mode: --quick (cut-down configs, not the paper's numbers)"; fi
    echo
    echo "| step | seconds | notes |"
    echo "|---|---:|---|"
    local i
    for i in "${!STEP_NAMES[@]}"; do
      echo "| ${STEP_NAMES[$i]} | ${STEP_SECONDS[$i]} | ${STEP_NOTES[$i]} |"
    done
    echo "| **total** | **$total** | wall clock of the whole script so far |"
    echo
    echo "Sweeps run with \`--resume\`: a step's seconds cover only the flights flown in this" \
         "invocation (see the notes). Logs of every step: \`$LOGS/\`."
  } > "$TIMING"
}

# run_step NAME NOTE-FUNCTION COMMAND...: runs COMMAND with its output also in $LOGS/NAME.log,
# records the seconds.
CURRENT_NOTE=""
run_step() {
  local name="$1"; shift
  local t0 log="$LOGS/$name.log"
  echo "==> [$name] $*"
  t0=$(date +%s.%N)
  "$@" 2>&1 | tee "$log"
  STEP_NAMES+=("$name")
  STEP_SECONDS+=("$(seconds_since "$t0")")
  STEP_NOTES+=("$CURRENT_NOTE")
  CURRENT_NOTE=""
  write_timing
}

# The sweep's own last line, e.g. "sweep paper-planning: 720 runs in 812 s (0 already recorded),
# 41 unsuccessful, 0 errors".
sweep_note() { grep -E '^sweep .*runs in' "$LOGS/$1.log" | tail -n1 | sed 's/|/\\|/g' || true; }

# quick_config SRC DST: SRC cut to 2 scenes and 2 world seeds (solves: at most 3 problems a flight).
quick_config() {
  "$PYTHON" - "$1" "$2" <<'EOF'
import json, sys
src, dst = sys.argv[1], sys.argv[2]
with open(src) as f:
    c = json.load(f)
c["name"] = c.get("name", "sweep") + "-quick"
for key in ("scenes", "world_seeds"):
    if isinstance(c.get(key), list):
        c[key] = c[key][:2]
if "runs_per_cell" in c:
    c["runs_per_cell"] = 1
if c.get("experiment") == "solves":
    solves = c.setdefault("solves", {})
    if solves.get("max_problems_per_flight", 0) in (0, None) or solves["max_problems_per_flight"] > 3:
        solves["max_problems_per_flight"] = 3
with open(dst, "w") as f:
    json.dump(c, f, indent=2)
EOF
}

# ideal_config SRC DST [LABEL...]: SRC with flight.profile "none" (the default, ideal vehicle),
# one run seed a world and its name suffixed "-calibration-ideal"; with LABELs, only the planners
# of those labels.
ideal_config() {
  "$PYTHON" - "$@" <<'EOF'
import json, sys
src, dst, labels = sys.argv[1], sys.argv[2], sys.argv[3:]
with open(src) as f:
    c = json.load(f)
c["name"] = c.get("name", "sweep") + "-calibration-ideal"
flight = c.get("flight") if isinstance(c.get("flight"), dict) else {}
c["flight"] = dict({"profile": "none"}, **{k: v for k, v in flight.items() if k != "profile"})
c["runs_per_cell"] = 1  # one run seed a world: the calibration compares cell means only
if labels:
    c["planners"] = [p for p in c.get("planners", []) if p.get("label") in labels]
    missing = [l for l in labels if l not in [p.get("label") for p in c["planners"]]]
    if missing:
        sys.exit(f"reproduce-paper: {src} has no planner labelled {', '.join(missing)}")
with open(dst, "w") as f:
    json.dump(c, f, indent=2)
EOF
}

# timing_config SRC DST SUFFIX hot|cold: the solves study SRC as one more independent run of a
# timing regime, named SRC's name + "-" SUFFIX, with Baseline, NEO and Previous only; hot keeps
# SRC's timing protocol, cold is single shots, unpinned, caches evicted before every solve.
timing_config() {
  "$PYTHON" - "$@" <<'EOF'
import json, sys
src, dst, suffix, regime = sys.argv[1:5]
with open(src) as f:
    c = json.load(f)
c["name"] = c.get("name", "sweep") + "-" + suffix
c["planners"] = [p for p in c.get("planners", []) if p.get("label") in ("Baseline", "NEO", "Previous")]
if regime == "cold":
    c.setdefault("solves", {})["timing"] = {"repeats": 1, "warmup": 0, "pin_cpu": -1,
                                             "evict_cache_kib": 16384}
with open(dst, "w") as f:
    json.dump(c, f, indent=2)
EOF
}

# config_for NAME SRC: the config a sweep step runs (SRC, or its quick cut).
config_for() {
  if [ ! -f "$2" ]; then
    echo "reproduce-paper: $2 not found (skip the step with --skip $1)" >&2
    exit 1
  fi
  if [ "$QUICK" = 1 ]; then
    quick_config "$2" "$OUT/configs/$(basename "$2")"
    echo "$OUT/configs/$(basename "$2")"
  else
    echo "$2"
  fi
}

# ---- build -----------------------------------------------------------------------------------
if [ -z "${WARMSTART_BIN:-}" ] && [ ! -x "$BIN" ]; then
  run_step build bash -c "cmake -S . -B build -DCMAKE_BUILD_TYPE=Release && cmake --build build -j2 --target warmstart"
fi

# report_tables DIR TABLE BASENAME [latex]: Markdown (+ LaTeX) + JSON tables into $REPORTS.
# DIR may be several directories separated by spaces (merged into one table).
report_tables() {
  local dirs=($1) table="$2" base="$3" latex="${4:-}"
  "$BIN" report "${dirs[@]}" --table "$table" -o "$REPORTS/$base.md"
  if [ -n "$latex" ]; then
    "$BIN" report "${dirs[@]}" --table "$table" --format latex -o "$REPORTS/$base.tex"
  fi
  "$BIN" report "${dirs[@]}" --table "$table" --format json -o "$REPORTS/$base.json"
  echo "wrote $REPORTS/$base.md${latex:+, $base.tex}, $base.json"
}

# sweep_jobs CONFIG: --jobs for CONFIG's sweep: 1 when its timing protocol pins the runs to one
# CPU (solves.timing.pin_cpu >= 0, e.g. neural-solves.json), else $JOBS.
sweep_jobs() {
  "$PYTHON" -c 'import json, sys
c = json.load(open(sys.argv[1]))
pin = c.get("solves", {}).get("timing", {}).get("pin_cpu", -1)
print(1 if pin >= 0 else sys.argv[2])' "$1" "$JOBS"
}

# sweep_and_report STEP CONFIG OUTDIR TABLE BASENAME [latex]
sweep_and_report() {
  local step="$1" config="$2" dir="$3" table="$4" base="$5" latex="${6:-}"
  run_step "$step-sweep" "$BIN" sweep "$config" --out "$dir" --jobs "$(sweep_jobs "$config")" \
    --resume
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(sweep_note "$step-sweep")"
  write_timing
  run_step "$step-report" report_tables "$dir" "$table" "$base" "$latex"
}

# fly_traces DIR SCENE...: one traced NEO flight per scene (world seed 1, fly's default run seed,
# the paper presets' profile and retry protocol).
fly_traces() {
  local dir="$1" scene; shift
  mkdir -p "$dir"
  for scene in "$@"; do
    # A failed flight exits non-zero but still writes its trace, which the figure shows.
    "$BIN" fly --scene "$scene" --seed 1 --initializer neural --profile paper-faithful \
      --set flight.retry=paper --trace "$dir/$scene.json" || echo "fly_traces: the $scene flight failed; its trace is kept"
    [ -s "$dir/$scene.json" ] || { echo "fly_traces: no trace for $scene" >&2; return 1; }
  done
}

# ---- a. b. planning ----------------------------------------------------------------------------
if ! skipped planning; then
  PLANNING_RUN=$(config_for planning "$PLANNING_CONFIG")
  PLANNING_EXTRA_RUN=$(config_for planning "$PLANNING_EXTRA_CONFIG")
  run_step planning-sweep "$BIN" sweep "$PLANNING_RUN" --out "$OUT/planning" --jobs "$JOBS" --resume
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(sweep_note planning-sweep)"
  run_step planning-extra-sweep "$BIN" sweep "$PLANNING_EXTRA_RUN" --out "$OUT/planning-extra" \
    --jobs "$JOBS" --resume
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(sweep_note planning-extra-sweep)"
  write_timing
  run_step planning-report report_tables "$OUT/planning $OUT/planning-extra" planning planning latex
  # The same flights against NEO's cheapest rival (Previous) and against NEO (its ablations).
  run_step planning-vs-previous-report "$BIN" report "$OUT/planning" "$OUT/planning-extra" \
    --table planning --reference Previous --format json -o "$REPORTS/planning-vs-previous.json"
  run_step planning-vs-neo-report "$BIN" report "$OUT/planning" "$OUT/planning-extra" \
    --table planning --reference NEO --format json -o "$REPORTS/planning-vs-neo.json"
  run_step planning-paper-text-report "$BIN" report "$OUT/planning" "$OUT/planning-extra" \
    --table planning --metric paper-text -o "$REPORTS/planning-paper-text.md"
fi

# ---- a'. the same planning study without the retry protocol (Baseline, NEO) ---------------------
if ! skipped noretry; then
  NORETRY_RUN=$(config_for noretry "$NORETRY_CONFIG")
  sweep_and_report noretry "$NORETRY_RUN" "$OUT/planning-noretry" planning planning-noretry
fi

# ---- c. tracking -------------------------------------------------------------------------------
if ! skipped tracking; then
  TRACKING_RUN=$(config_for tracking "$TRACKING_CONFIG")
  sweep_and_report tracking "$TRACKING_RUN" "$OUT/tracking" tracking tracking
fi

# ---- c'. calibration against the paper's absolute numbers -------------------------------------
if ! skipped calibration; then
  MISSING=$(calibration_input_missing now)
  if [ -n "$MISSING" ]; then
    echo "reproduce-paper: calibration needs $OUT/$MISSING/runs.jsonl (the paper-faithful" \
         "$MISSING sweep: run the $MISSING step, or --skip calibration)" >&2
    exit 1
  fi
  IDEAL_PLANNING_RUN="$OUT/configs/$(basename "$PLANNING_CONFIG" .json)-calibration-ideal.json"
  IDEAL_TRACKING_RUN="$OUT/configs/$(basename "$TRACKING_CONFIG" .json)-calibration-ideal.json"
  IDEAL_SOURCE=$(config_for calibration "$PLANNING_CONFIG")
  ideal_config "$IDEAL_SOURCE" "$IDEAL_PLANNING_RUN" Baseline NEO
  IDEAL_SOURCE=$(config_for calibration "$TRACKING_CONFIG")
  ideal_config "$IDEAL_SOURCE" "$IDEAL_TRACKING_RUN"
  run_step calibration-planning-sweep "$BIN" sweep "$IDEAL_PLANNING_RUN" \
    --out "$OUT/calibration-ideal-planning" --jobs "$JOBS" --resume
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(sweep_note calibration-planning-sweep)"
  run_step calibration-tracking-sweep "$BIN" sweep "$IDEAL_TRACKING_RUN" \
    --out "$OUT/calibration-ideal-tracking" --jobs "$JOBS" --resume
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(sweep_note calibration-tracking-sweep)"
  write_timing
  run_step calibration-report report_tables \
    "$OUT/planning $OUT/tracking $OUT/calibration-ideal-planning $OUT/calibration-ideal-tracking" \
    calibration calibration
  # The scenes' geometry beside the paper's worlds (--quick: the quick planning config's scenes
  # and world seeds; else the script's defaults, the paper's 9 scenes x world seeds 1-20).
  SCENE_DIFFICULTY_ARGS=()
  if [ "$QUICK" = 1 ]; then
    # Assigned first, so that a failure of the Python stops the script (set -e).
    QUICK_SCENE_ARGS="$("$PYTHON" -c 'import json, sys
c = json.load(open(sys.argv[1]))
print("--scenes", ",".join(c["scenes"]), "--seeds", ",".join(map(str, c["world_seeds"])))' \
      "$IDEAL_PLANNING_RUN")"
    read -r -a SCENE_DIFFICULTY_ARGS <<< "$QUICK_SCENE_ARGS"
  fi
  run_step scene-difficulty "$PYTHON" scripts/scene_difficulty.py --bin "$BIN" \
    "${SCENE_DIFFICULTY_ARGS[@]}" --out-md "$REPORTS/scene-difficulty.md" \
    --out-json "$REPORTS/scene-difficulty.json"
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(grep -E '^scene_difficulty.py: .* in ' \
    "$LOGS/scene-difficulty.log" | tail -n1 || true)"
  write_timing
fi

# ---- d. cases ----------------------------------------------------------------------------------
if ! skipped cases; then
  CASES_RUN=$(config_for cases "$CASES_CONFIG")
  sweep_and_report cases "$CASES_RUN" "$OUT/cases" cases cases
fi

# ---- e. solves, and the timing study in both regimes -----------------------------------------
# Hot: the solves study's own protocol (warm-up, median of repeats, one pinned CPU, --jobs 1),
# three independent runs (the study itself, then two more with Baseline, NEO and Previous).
# Cold: single shots, unpinned, --jobs $JOBS like the flights, the caches filled with 16 MiB of
# other data before every solve (solves.timing.evict_cache_kib), three runs. Each run is its own
# sweep (its own config hash), and the pooled reports pair problems within a run only.
if ! skipped solves; then
  SOLVES_RUN=$(config_for solves "$SOLVES_CONFIG")
  sweep_and_report solves "$SOLVES_RUN" "$OUT/neural-solves" solves neural-solves
  HOT_DIRS="$OUT/neural-solves"
  COLD_DIRS=""
  for k in 2 3; do
    timing_config "$SOLVES_RUN" "$OUT/configs/neural-solves-hot-$k.json" "hot-$k" hot
    sweep_and_report "solves-hot-$k" "$OUT/configs/neural-solves-hot-$k.json" \
      "$OUT/neural-solves-hot-$k" solves "neural-solves-hot-$k"
    HOT_DIRS="$HOT_DIRS $OUT/neural-solves-hot-$k"
  done
  for k in 1 2 3; do
    timing_config "$SOLVES_RUN" "$OUT/configs/neural-solves-cold-$k.json" "cold-$k" cold
    sweep_and_report "solves-cold-$k" "$OUT/configs/neural-solves-cold-$k.json" \
      "$OUT/neural-solves-cold-$k" solves "neural-solves-cold-$k"
    COLD_DIRS="$COLD_DIRS $OUT/neural-solves-cold-$k"
  done
  run_step solves-hot-report report_tables "$HOT_DIRS" solves neural-solves-hot
  run_step solves-cold-report report_tables "$COLD_DIRS" solves neural-solves-cold
fi

# ---- e''. variance between and within worlds -------------------------------------------------
if ! skipped variance; then
  VARIANCE_RUN=$(config_for variance "$VARIANCE_CONFIG")
  run_step variance-sweep "$BIN" sweep "$VARIANCE_RUN" --out "$OUT/variance-components" \
    --jobs "$JOBS" --resume
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(sweep_note variance-sweep)"
  write_timing
  run_step variance-report "$PYTHON" scripts/variance_components.py "$OUT/variance-components" \
    --json "$REPORTS/variance-components.json" --md "$REPORTS/variance-components.md"
fi

# ---- e'. the held-out spread over the three training seeds' models ---------------------------
if ! skipped seeds; then
  SEEDS_RUN=$(config_for seeds "$SEEDS_CONFIG")
  sweep_and_report seeds "$SEEDS_RUN" "$OUT/neural-seeds" solves neural-seeds
fi

# ---- f. figures --------------------------------------------------------------------------------
if ! skipped figures; then
  if [ ! -f "$OUT/planning/runs.jsonl" ]; then
    echo "reproduce-paper: figures need $OUT/planning/runs.jsonl (run the planning step)" >&2
    exit 1
  fi
  # One traced NEO flight per scene of the planning config.
  FIGURES_CONFIG=$(config_for figures "$PLANNING_CONFIG")
  SCENE_LIST=$("$PYTHON" -c 'import json, sys; print("\n".join(json.load(open(sys.argv[1]))["scenes"]))' \
    "$FIGURES_CONFIG")
  mapfile -t SCENES <<< "$SCENE_LIST"
  TRACES=()
  for scene in "${SCENES[@]}"; do TRACES+=("$OUT/traces/$scene.json"); done
  run_step figures-traces fly_traces "$OUT/traces" "${SCENES[@]}"
  rm -rf "$FIGURES"
  run_step figures-plots "$PYTHON" scripts/plot_report.py "$OUT/planning" "$OUT/planning-extra" -o "$FIGURES" \
    --formats png --traces "${TRACES[@]}"
fi

# ---- f'. solver sensitivity of the iteration claim (issue 28) ---------------------------------
if ! skipped solvers; then
  SOLVERS_RUN=$(config_for solvers "$SOLVER_SENSITIVITY_CONFIG")
  run_step solvers-sweep "$BIN" sweep "$SOLVERS_RUN" --out "$OUT/solver-sensitivity" \
    --jobs "$(sweep_jobs "$SOLVERS_RUN")" --resume
  STEP_NOTES[${#STEP_NOTES[@]}-1]="$(sweep_note solvers-sweep)"
  write_timing
  run_step solvers-report "$PYTHON" scripts/solver_sensitivity.py "$OUT/solver-sensitivity" \
    --json "$REPORTS/solver-sensitivity.json" --md "$REPORTS/solver-sensitivity.md" \
    --figure "$FIGURES/solver-sensitivity.png"
fi

# ---- g. summary --------------------------------------------------------------------------------
write_timing
if ! skipped summary; then
  SUMMARY_ARGS=(--planning "$REPORTS/planning.json" --timing "$SUMMARY_TIMING"
                -o "$REPORTS/summary.md")
  if [ -f "$REPORTS/tracking.json" ]; then SUMMARY_ARGS+=(--tracking "$REPORTS/tracking.json"); fi
  if [ -f "$REPORTS/neural-solves.json" ]; then
    SUMMARY_ARGS+=(--solves "$REPORTS/neural-solves.json")
  fi
  if [ -f "$REPORTS/planning-vs-previous.json" ]; then
    SUMMARY_ARGS+=(--versus-previous "$REPORTS/planning-vs-previous.json")
  fi
  if [ -f "$REPORTS/planning-vs-neo.json" ]; then
    SUMMARY_ARGS+=(--versus-neo "$REPORTS/planning-vs-neo.json")
  fi
  if [ -f "$REPORTS/neural-solves-hot.json" ] && [ -f "$REPORTS/neural-solves-cold.json" ]; then
    SUMMARY_ARGS+=(--solves-hot "$REPORTS/neural-solves-hot.json"
                   --solves-cold "$REPORTS/neural-solves-cold.json")
  fi
  if [ -f "$REPORTS/variance-components.json" ]; then
    SUMMARY_ARGS+=(--variance "$REPORTS/variance-components.json")
  fi
  if [ -f "$REPORTS/planning-noretry.json" ]; then
    SUMMARY_ARGS+=(--noretry "$REPORTS/planning-noretry.json")
  fi
  if [ -f "$REPORTS/neural-seeds.json" ]; then
    SUMMARY_ARGS+=(--seeds "$REPORTS/neural-seeds.json")
  fi
  if [ -f "$REPORTS/solver-sensitivity.json" ]; then
    SUMMARY_ARGS+=(--solver-sensitivity "$REPORTS/solver-sensitivity.json")
  fi
  if [ -f "$REPORTS/calibration.json" ]; then
    SUMMARY_ARGS+=(--calibration "$REPORTS/calibration.json")
  fi
  if [ -f "$REPORTS/scene-difficulty.json" ]; then
    SUMMARY_ARGS+=(--scene-difficulty "$REPORTS/scene-difficulty.json")
  fi
  # The network-size study on validation worlds (scripts/train-neo.sh --from sizes).
  if [ -f models/sizes/validation.json ]; then
    SUMMARY_ARGS+=(--sizes models/sizes/validation.json --tradeoff-figure "$FIGURES/neo-tradeoff.png")
  fi
  run_step summary "$PYTHON" scripts/paper_summary.py "${SUMMARY_ARGS[@]}"
fi
write_timing

echo
echo "reproduce-paper: done in $(seconds_since "$START_ALL") s; reports in $REPORTS/"
ls -1 "$REPORTS"
