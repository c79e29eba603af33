#!/usr/bin/env bash
# LibTorch is loaded only by commands that run a network: `--version` and a scene command start
# without it (glibc's loader trace, LD_DEBUG=libs, names every library it initialises); a
# learned command loads it and works, from the build tree and from an installed copy
# (`cmake --install`: bin/ + lib/); an installation without libsafevln_nn_torch.so refuses
# a learned command with one line naming the library (exit 2) and still runs the others.
set -u
BIN=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")
DATA=$2
BUILD=$(dirname "$(dirname "$BIN")")
SRC=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
ROOM="$DATA/scenes/simple_room.glb"
MODEL="$SRC/models/waypoint/waypoint.ckpt"

# torch_loaded <command...>: exit 0 when the command initialised libtorch.
torch_loaded() {
  LD_DEBUG=libs "$@" 2>&1 >/dev/null | grep -q 'calling init: .*/libtorch'
}
expect_no_torch() {
  if torch_loaded "$@"; then echo "FAIL: libtorch loaded by: $*"; fail=1; else echo "ok: no torch: $*"; fi
}
expect_torch_ok() {  # the command succeeds and loaded libtorch
  if ! "$@" >"$TMP/out" 2>"$TMP/err"; then
    echo "FAIL (rc=$?): $*"; cat "$TMP/err"; fail=1
  elif ! torch_loaded "$@"; then
    echo "FAIL: libtorch not loaded by: $*"; fail=1
  else
    echo "ok: torch: $*"
  fi
}

cd "$TMP" || exit 1
"$BIN" gen benchmark --tiny-only --out bench --no-progress >/dev/null || exit 1
HEATMAP=(viz heatmap --split tiny --data-dir bench --house 0 --viewpoint 0 --waypoint-model "$MODEL")

# 1. The build tree.
expect_no_torch "$BIN" --version
expect_no_torch "$BIN" scene info "$ROOM"
expect_no_torch "$BIN" eval --agent etpnav --planner teacher --waypoints geometric --split tiny \
  --data-dir bench --max-episodes 1 --threads 1 --out geo
expect_torch_ok "$BIN" "${HEATMAP[@]}" --out build_fig

# 2. An installed copy finds libsafevln_nn_torch.so beside libsafevln_nn.so.
cmake --install "$BUILD" --prefix "$TMP/inst" >/dev/null || { echo "FAIL: cmake --install"; exit 1; }
INST="$TMP/inst/bin/safevln"
expect_no_torch "$INST" --version
expect_torch_ok "$INST" "${HEATMAP[@]}" --out inst_fig
FIG=tiny_house0_viewpoint0.png  # viz heatmap's file name in its --out directory
if ! cmp -s "build_fig/$FIG" "inst_fig/$FIG"; then
  echo "FAIL: installed copy drew another heatmap"; fail=1
fi

# 3. Without the torch half: one line naming it, exit 2, nothing written; the rest still works.
LIB="$(cd "$TMP/inst/lib" && pwd -P)/libsafevln_nn_torch.so"
rm -f "$LIB"
"$INST" "${HEATMAP[@]}" --out missing_fig >"$TMP/out" 2>"$TMP/err"
rc=$?
if [ $rc -ne 2 ] || [ "$(grep -c . "$TMP/err")" -ne 1 ] || ! grep -qF "error: $LIB: " "$TMP/err"; then
  echo "FAIL (rc=$rc, want 2 and one line naming $LIB):"; cat "$TMP/err"; fail=1
else
  echo "ok (2): $(cat "$TMP/err")"
fi
if [ -e missing_fig ]; then echo "FAIL: missing_fig/ was written"; fail=1; fi
if ! "$INST" scene info "$ROOM" >/dev/null 2>&1; then echo "FAIL: scene info without torch"; fail=1; fi

exit $fail
