#!/usr/bin/env bash
# Start-up cost of the CLI and of test binaries: the median wall time of N runs of each command,
# and whether LibTorch was mapped (LD_DEBUG=libs, glibc's loader trace). A process start is a
# few milliseconds; loading libtorch and its dependencies adds about 0.7 s, which is what this
# measures. Not part of the test suite (timings depend on the machine).
#
#   bench/startup.sh [BUILD_DIR] [RUNS]     (defaults: build, 10)
#
# Prints one line per command: median and min/max in ms, and "torch" or "no torch".
set -u
BUILD=${1:-build}
RUNS=${2:-10}
DATA=$(cd "$(dirname "$0")/../.." && pwd)/shared/data
ROOM=$DATA/scenes/simple_room.glb

# median_ms <command...>: runs it RUNS times, prints "median min max" in ms.
median_ms() {
  local t=() i start end
  for ((i = 0; i < RUNS; i++)); do
    start=$(date +%s%N)
    "$@" >/dev/null 2>&1
    end=$(date +%s%N)
    t+=($(((end - start) / 1000000)))
  done
  printf '%s\n' "${t[@]}" | sort -n | awk '{a[NR] = $1} END {
    m = NR % 2 ? a[(NR + 1) / 2] : (a[NR / 2] + a[NR / 2 + 1]) / 2
    printf "%7.1f ms  (min %d, max %d)", m, a[1], a[NR]}'
}

# torch_state <command...>: "torch" when the loader mapped libtorch for the command.
torch_state() {
  if LD_DEBUG=libs "$@" 2>&1 >/dev/null | grep -q 'calling init: .*libtorch'; then
    echo "torch"
  else
    echo "no torch"
  fi
}

measure() {
  local label=$1; shift
  if [ ! -x "$1" ]; then
    printf '%-44s (not built: %s)\n' "$label" "$1"
    return
  fi
  printf '%-44s %s  %s\n' "$label" "$(median_ms "$@")" "$(torch_state "$@")"
}

echo "median of $RUNS runs, build tree $BUILD"
measure "safevln --version" "$BUILD/bin/safevln" --version
measure "safevln scene info simple_room.glb" "$BUILD/bin/safevln" scene info "$ROOM"
measure "grid_test --gtest_list_tests" "$BUILD/tests/grid/grid_test" --gtest_list_tests
measure "core_test --gtest_list_tests" "$BUILD/tests/core/core_test" --gtest_list_tests
measure "heatmap_test --gtest_list_tests" "$BUILD/tests/agent/heatmap_test" --gtest_list_tests
measure "eval_test --gtest_list_tests" "$BUILD/tests/eval/eval_test" --gtest_list_tests
measure "waypoint_model_test --gtest_list_tests" "$BUILD/tests/nn/waypoint_model_test" \
  --gtest_list_tests
