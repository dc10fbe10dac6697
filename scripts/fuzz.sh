#!/usr/bin/env bash
# Builds the libFuzzer targets (fuzz/, clang-14, ASan + UBSan) in build-fuzz and runs each for
# SECONDS (default 20) on a scratch copy of its seed corpus (fuzz/corpus/TARGET) plus its
# regression inputs (fuzz/regressions/TARGET). Prints the executions per target; exits 1 when
# a target finds a crash, a sanitizer report, a leak, a timeout (> 5 s) or an out-of-memory
# (> 2048 MB), keeping the input under BUILD/fuzz-artifacts/TARGET/. docs/reliability.md.
#   scripts/fuzz.sh [SECONDS] [TARGET...]
# Environment: WARMSTART_FUZZ_BUILD_DIR (build-fuzz), WARMSTART_FUZZ_JOBS (nproc),
# WARMSTART_FUZZ_SEED (libFuzzer's -seed; unset: a random seed per run).
set -euo pipefail
cd "$(dirname "$0")/.."
root="$(pwd)"
seconds="${1:-20}"
shift || true
build="$(realpath -m "${WARMSTART_FUZZ_BUILD_DIR:-build-fuzz}")"
jobs="${WARMSTART_FUZZ_JOBS:-$(nproc)}"

all_targets=()
for dir in fuzz/corpus/*/; do all_targets+=("$(basename "$dir")"); done
if [ $# -gt 0 ]; then targets=("$@"); else targets=("${all_targets[@]}"); fi

start=$(date +%s)
CC=clang-14 CXX=clang++-14 cmake -S . -B "$build" -DCMAKE_BUILD_TYPE=Debug \
  -DCMAKE_CXX_FLAGS_DEBUG="-O1 -gline-tables-only" -DWARMSTART_FUZZ=ON \
  -DWARMSTART_BUILD_TESTS=OFF -DWARMSTART_BUILD_BENCHMARKS=OFF >/dev/null
fuzzers=()
for t in "${targets[@]}"; do fuzzers+=("${t}_fuzzer"); done
cmake --build "$build" -j"$jobs" --target "${fuzzers[@]}"
echo "fuzz: built ${#fuzzers[@]} targets in $(($(date +%s) - start)) s"

scratch="$(mktemp -d)"
trap 'rm -rf "$scratch"' EXIT
failed=()
summary=""
for t in "${targets[@]}"; do
  work="$scratch/$t"
  artifacts="$build/fuzz-artifacts/$t"
  mkdir -p "$work/corpus" "$artifacts"
  cp -r "fuzz/corpus/$t/." "$work/corpus/"
  inputs=("$work/corpus")
  if [ -d "fuzz/regressions/$t" ]; then inputs+=("$root/fuzz/regressions/$t"); fi
  options=(-max_total_time="$seconds" -timeout=5 -rss_limit_mb=2048 -print_final_stats=1
           -artifact_prefix="$artifacts/")
  if [ -f "fuzz/dict/$t.dict" ]; then options+=(-dict="$root/fuzz/dict/$t.dict"); fi
  if [ -n "${WARMSTART_FUZZ_SEED:-}" ]; then options+=(-seed="$WARMSTART_FUZZ_SEED"); fi
  status=ok
  # Run from the scratch copy (crash-*, leak-* and timeout-* files go to $artifacts).
  if ! (cd "$work" && "$build/fuzz/${t}_fuzzer" "${options[@]}" "${inputs[@]}" >"$work/log" 2>&1); then
    status=FAILED
    failed+=("$t")
    echo "fuzz: $t: FAILED; log tail:"
    tail -n 60 "$work/log"
    cp "$work/log" "$artifacts/log"
  fi
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$work/log" | tail -n 1)
  summary+=$(printf '%-24s %12s executions in %ss  %s' "$t" "${execs:-?}" "$seconds" "$status")$'\n'
done
echo "fuzz: results (${seconds}s per target)"
printf '%s' "$summary"
echo "fuzz: total $(($(date +%s) - start)) s"
if [ ${#failed[@]} -gt 0 ]; then
  echo "fuzz: findings in: ${failed[*]} (inputs under $build/fuzz-artifacts/)"
  exit 1
fi
