#!/usr/bin/env bash
# The whole test suite under AddressSanitizer + UndefinedBehaviorSanitizer, then the threaded
# code (sweeps with --jobs 2, the camera's row threads, map snapshot publication, stress jobs)
# under ThreadSanitizer. Any report fails the run. Tests that fly whole sweeps take their small
# mode (WARMSTART_SMALL_TESTS). Build directories: build-asan, build-tsan.
#   bash scripts/sanitize.sh [asan|tsan|all]
set -euo pipefail
cd "$(dirname "$0")/.."
what="${1:-all}"
jobs="$(nproc)"
export WARMSTART_SMALL_TESTS=1
start=$(date +%s)

if [ "$what" = asan ] || [ "$what" = all ]; then
  cmake -S . -B build-asan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWARMSTART_SANITIZE=ON \
    -DWARMSTART_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-asan -j"$jobs"
  ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:detect_stack_use_after_return=1 \
  UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan -j"$jobs" --output-on-failure --timeout 1800
  echo "sanitize: ASan+UBSan suite passed after $(( $(date +%s) - start )) s"
fi

if [ "$what" = tsan ] || [ "$what" = all ]; then
  cmake -S . -B build-tsan -DCMAKE_BUILD_TYPE=RelWithDebInfo -DWARMSTART_TSAN=ON \
    -DWARMSTART_BUILD_BENCHMARKS=OFF >/dev/null
  cmake --build build-tsan -j"$jobs" --target warmstart sweep_runner_test sweep_cli_test \
    depth_camera_test occupancy_map_test stress_test
  TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:suppressions=$PWD/tests/support/tsan_suppressions.txt" \
    ctest --test-dir build-tsan -j"$jobs" --output-on-failure --timeout 1800 \
      -R 'SweepRunnerTest|SweepCliTest|IsolatedSweepCliTest|DepthCameraTest\.ThreadCount|ReadersNeverSeeATornMap|StressRunTest'
  echo "sanitize: TSan on the threaded code passed after $(( $(date +%s) - start )) s"
fi
