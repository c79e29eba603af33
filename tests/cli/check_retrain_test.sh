#!/usr/bin/env bash
# `safevln check retrain` on synthetic manifests and runs: exit 0 inside the tolerance, 1 when
# a value is outside or missing, 2 for a manifest without a tolerance. The best epoch must be
# chosen as the trainer chooses it (lowest target_to_prediction_m among predictor epochs).
set -u
BIN=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
expect_rc() {  # expect_rc <rc> <command...>
  local want=$1; shift
  "$@" >out.txt 2>&1
  local rc=$?
  if [ $rc -ne "$want" ]; then echo "FAIL (rc=$rc, want $want): $*"; cat out.txt; fail=1;
  else echo "ok (rc=$rc): $*"; fi
}
cat >manifest.json <<'J'
{"retrain_tolerance": {"values": {
  "/val_loss": {"min": 5.5, "max": 6.5},
  "/metrics/waypoint_collision": {"min": 0.02, "max": 0.05}}}}
J
echo '{}' >no_tolerance.json
# epoch 3 is best by distance (0.40 < 0.45) although epoch 4 has the lower val loss.
log() {  # log <dir> <wc of epoch 3>
  mkdir -p "$1"
  cat >"$1/train_log.json" <<J
{"epochs": [
 {"epoch": 1, "phase": "pretrain", "val_loss": 0.1},
 {"epoch": 2, "phase": "predictor", "val_loss": 7.0,
  "metrics": {"target_to_prediction_m": 0.60, "waypoint_collision": 0.09}},
 {"epoch": 3, "phase": "predictor", "val_loss": 6.0,
  "metrics": {"target_to_prediction_m": 0.40, "waypoint_collision": $2}},
 {"epoch": 4, "phase": "predictor", "val_loss": 5.0,
  "metrics": {"target_to_prediction_m": 0.45, "waypoint_collision": 0.03}}]}
J
}
log inside 0.035
log outside 0.06
mkdir -p export
echo '{"best": {"epoch": 9, "val_loss": 6.1, "metrics": {}}}' >export/manifest.json
expect_rc 0 "$BIN" check retrain --manifest manifest.json --run inside
grep -q "ok      /metrics/waypoint_collision = 0.035" out.txt || { echo "FAIL: best epoch"; fail=1; }
expect_rc 1 "$BIN" check retrain --manifest manifest.json --run outside
grep -q "OUTSIDE /metrics/waypoint_collision" out.txt || { echo "FAIL: no OUTSIDE"; fail=1; }
expect_rc 1 "$BIN" check retrain --manifest manifest.json --run export
grep -q "MISSING /metrics/waypoint_collision" out.txt || { echo "FAIL: no MISSING"; fail=1; }
expect_rc 2 "$BIN" check retrain --manifest no_tolerance.json --run inside
expect_rc 2 "$BIN" check retrain --manifest manifest.json --run nosuch
exit $fail
