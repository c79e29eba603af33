#!/usr/bin/env bash
# Runs and files checked against each other through the real CLI: bad input exits 2 with one
# stderr line naming the file and the field; a check that ran and found problems exits 1.
set -u
BIN=$1
DATA=$2
REPO=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
PY=/usr/bin/python3  # Debian python3 (scripts/setup), standard library only

expect() {  # expect <exit code> <needle-in-stderr> <command...>
  local want=$1 needle=$2; shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  local lines
  lines=$(grep -c . "$TMP/err")
  if [ $rc -ne "$want" ] || { [ "$want" -eq 2 ] && [ "$lines" -ne 1 ]; } ||
     ! grep -qF -- "$needle" "$TMP/err" "$TMP/out"; then
    echo "FAIL (rc=$rc want $want, $lines stderr lines, want '$needle'): $*"
    cat "$TMP/err"; fail=1
  else
    echo "ok ($rc): $(head -c 300 "$TMP/err")"
  fi
}
expect_ok() {  # expect_ok <command...>
  if ! "$@" >"$TMP/out" 2>"$TMP/err"; then echo "FAIL (rc=$?): $*"; cat "$TMP/err"; fail=1; fi
}

cd "$TMP" || exit 1
"$BIN" gen benchmark --tiny-only --out bench --no-progress >/dev/null || exit 1
EPS=bench/tiny/tiny.json.gz

# 1. A model directory the user named must hold the models; no silent teacher fallback.
expect 2 "$TMP/nomodel/planner.ckpt: --agent-model" \
  "$BIN" eval --agent etpnav --agent-model "$TMP/nomodel" --split tiny --data-dir bench --out r
mkdir -p half && printf 'x' > half/planner.ckpt
expect 2 "half/rgb_encoder.ckpt: --agent-model" \
  "$BIN" eval --agent etpnav --agent-model half --split tiny --data-dir bench --out r
expect 2 "--agent-model" \
  "$BIN" eval --agent etpnav --planner teacher --agent-model half --split tiny --data-dir bench --out r
[ -e r ] && { echo "FAIL: a refused eval wrote r/"; fail=1; }
# A binary with no models beside it: `auto` falls back, says so on stderr, records it.
mkdir -p lone/bin && cp "$BIN" lone/bin/safevln
(cd lone && ./bin/safevln eval --agent etpnav --split tiny --data-dir ../bench --max-episodes 2 \
   --out fb --json >/dev/null 2>err)
if [ "$(grep -c 'note: --planner auto: no learned planner' lone/err)" -ne 1 ] ||
   [ "$(grep -c 'note: --waypoints auto: no waypoint model' lone/err)" -ne 1 ] ||
   ! grep -q '"planner_resolved":"teacher"' <(tr -d ' \n' < lone/fb/metrics.json) ||
   ! grep -q '"planner_fallback_reason"' lone/fb/metrics.json ||
   ! grep -q '"waypoints_resolved":"geometric"' <(tr -d ' \n' < lone/fb/metrics.json); then
  echo "FAIL: the fallback was not announced and recorded"; cat lone/err; fail=1
else
  echo "ok: fallback announced and recorded"
fi

# The released preset sets its values and records them; a flag given explicitly wins.
expect_ok "$BIN" eval --agent etpnav --planner teacher --waypoints geometric --safe-vln full \
  --preset released --delta 0.001 --split tiny --data-dir bench --max-episodes 3 --out pr
meta=$(tr -d ' \n' < pr/metrics.json)
for want in '"preset":{"overridden":["--delta"],"preset":"released","set":{"--mask":"2d@0.24,bin=median,unseen=blocked","--reselect-after":"trapped","--reselections-per-step":"1","--tryout":"motion"}}' \
            '"delta":0.0010000000474974513' '"mask":"2d@0.24,bin=median,unseen=blocked"' \
            '"reselect_after":"trapped"' '"tryout":"motion"' '"reselections_per_step":1'; do
  grep -qF -- "$want" <<<"$meta" || { echo "FAIL: pr/metrics.json lacks $want"; fail=1; }
done
grep -qF '"trapped":' pr/episodes.jsonl || { echo "FAIL: no trapped count per episode"; fail=1; }
expect_ok "$BIN" eval --agent etpnav --planner teacher --waypoints geometric --safe-vln full \
  --preset cspace --split tiny --data-dir bench --max-episodes 3 --out pc
grep -qF '"mask":"2d@0.24,bin=median,unseen=blocked,c=0.25"' <(tr -d ' \n' < pc/metrics.json) &&
  grep -qF '"--delta":"0.01"' <(tr -d ' \n' < pc/metrics.json) ||
  { echo "FAIL: --preset cspace not applied and recorded"; fail=1; }
# The paper preset is the defaults: the same run as no preset.
expect_ok "$BIN" eval --agent etpnav --planner teacher --waypoints geometric --safe-vln full \
  --split tiny --data-dir bench --max-episodes 3 --out pd
expect_ok "$BIN" eval --agent etpnav --planner teacher --waypoints geometric --safe-vln full \
  --preset paper --split tiny --data-dir bench --max-episodes 3 --out pp
cmp -s pd/trajectories.jsonl pp/trajectories.jsonl || { echo "FAIL: --preset paper is not the defaults"; fail=1; }
cmp -s pd/trajectories.jsonl pr/trajectories.jsonl && { echo "FAIL: --preset released changed nothing"; fail=1; }

# 2. compare pairs runs only on the same episodes.
expect_ok "$BIN" eval --split tiny --data-dir bench --out a
expect_ok "$BIN" eval --split tiny --data-dir bench --agent random --out b
expect_ok "$BIN" eval --split tiny --data-dir bench --agent random --max-episodes 6 --out b6
grep -q '"instruction_text"' a/results.json || { echo "FAIL: no instruction_text"; fail=1; }
expect 0 "" "$BIN" compare a b
expect 2 "b6/results.json: episode ids: holds 6 episodes, a/results.json 12, 6 shared" \
  "$BIN" compare a b6
expect 0 "--common-subset: 6 episodes compared (A holds 12, B 6)" \
  "$BIN" compare a b6 --common-subset
"$BIN" compare a b6 --common-subset --json > subset.json
grep -q '"common_subset":{"compared":6' subset.json || { echo "FAIL: subset not recorded"; fail=1; }
expect 2 "a/metrics.json: aggregate" "$BIN" compare a a/metrics.json
sed 's#"scene_id": *"scenes/[a-z0-9_]*/#"scene_id": "scenes/other/#' b/results.json > scene.json
expect 2 "scene.json: episode 1.scene_id" "$BIN" compare a scene.json
sed 's#"instruction_text": *"\([a-z]\)#"instruction_text": "X\1#' b/results.json > text.json
expect 2 "text.json: episode 1.instruction_text" "$BIN" compare a text.json
sed -E '0,/"success": [0-9.e+-]+/s//"success": "yes"/' b/results.json > value.json
expect 2 "value.json: episode 1.success" "$BIN" compare a value.json
expect 2 "--permutations: must be >= 1000" "$BIN" compare a b --permutations 0
expect 2 "--bootstrap: must be >= 1000" "$BIN" compare a b --bootstrap 10

# 3. --gt must belong to the episodes.
gunzip -c bench/tiny/tiny_gt.json.gz |
  sed -E '0,/"locations": \[\[[-0-9.e]+/s//"locations": [[99.5/' > gt_shift.json
expect 2 "gt_shift.json: episode 1: locations[0]" \
  "$BIN" eval --split tiny --data-dir bench --gt gt_shift.json --out g
expect 2 "val_unseen_gt.json.gz: episode 1" \
  "$BIN" eval --split tiny --data-dir bench --gt "$DATA/r2r-ce/val_unseen_gt.json.gz" --out g
[ -e g ] && { echo "FAIL: a refused eval wrote g/"; fail=1; }

# 4. The learned planner reads the 100 words of its vocab.json; the tiny split has its own,
# smaller vocab, and a vocab of the same size with two words swapped numbers them otherwise.
expect 2 "tiny.json.gz: instruction_vocab: not the vocabulary the learned planner" \
  "$BIN" eval --agent etpnav --split tiny --data-dir bench --out v
expect_ok "$BIN" eval --agent etpnav --planner teacher --split tiny --data-dir bench \
  --max-episodes 1 --out v
gunzip -c "$EPS" > tiny.json
$PY - "$REPO/models/agent/vocab.json" <<'PYEOF'
import json, sys
d = json.load(open("tiny.json"))
v = json.load(open(sys.argv[1]))["instruction_vocab"]
w = v["word_list"]
w[5], w[6] = w[6], w[5]
v["word2idx_dict"] = v["stoi"] = {x: i for i, x in enumerate(w)}
v["itos"] = w
d["instruction_vocab"] = v
json.dump(d, open("swapped.json", "w"))
PYEOF
expect 2 "swapped.json: instruction_vocab: not the vocabulary the learned planner in" \
  "$BIN" eval --agent etpnav --episodes swapped.json --scenes-dir bench --out v2
grep -q 'word 5 is' "$TMP/err" || { echo "FAIL: the message does not name word 5"; fail=1; }
# A model directory without vocab.json: checked by size, said on stderr and in the run config.
mkdir -p novocab && cp "$REPO"/models/agent/*.ckpt novocab/
expect_ok "$BIN" eval --agent etpnav --agent-model novocab --episodes swapped.json \
  --scenes-dir bench --max-episodes 1 --out v3
grep -q "checked by size only" "$TMP/err" || { echo "FAIL: size-only check not announced"; fail=1; }
grep -q '"planner_vocab_check": "size only' v3/run_config.json ||
  { echo "FAIL: size-only check not recorded"; fail=1; }

# 5. Impossible episodes: data check reports them (exit 1), eval refuses them (exit 2).
gunzip -c "$EPS" > eps.json
mk() {  # mk <name> <python statement on episode e = the third episode>
  $PY - "$2" > "$1.json" <<'PYEOF'
import json, sys
d = json.load(open("eps.json")); e = d["episodes"][2]
exec(sys.argv[1])
print(json.dumps(d))
PYEOF
}
mk far 'e["start_position"] = [1e30, 0.0, 0.0]'
mk outside 'e["goals"][0]["position"][0] += 60'
mk offmesh 'e["start_position"][1] += 2.5'
mk radius 'e["goals"][0]["radius"] = -1.0'
mk nan 'e["start_position"][0] = float("nan")'
mk infrot 'e["start_rotation"][1] = float("inf")'
mk nonunit 'e["start_rotation"] = [0.0, 0.5, 0.0, 0.5]'
ID=$($PY -c 'import json; print(json.load(open("eps.json"))["episodes"][2]["episode_id"])')
for c in far:start_position outside:goals[0].position offmesh:start_position \
         radius:goals[0].radius nan:start_position infrot:start_rotation nonunit:start_rotation; do
  name=${c%%:*} field=${c#*:}
  expect 1 "$name.json: episode $ID (index 2): $field" "$BIN" data check $name.json --scenes-dir bench
  expect 2 "$name.json: episode $ID (index 2): $field" \
    "$BIN" eval --episodes $name.json --scenes-dir bench --out e
done
[ -e e ] && { echo "FAIL: a refused eval wrote e/"; fail=1; }
expect 0 "" "$BIN" data check "$EPS" --scenes-dir bench

# 6. The raw R2R-CE release does not pad instruction_tokens: not a tokenizer mismatch.
gunzip -c "$DATA/r2r-ce/val_unseen.json.gz" | sed -E 's/(, 0)+\]/]/g' > unpadded.json
if grep -q ', 0, 0\]' unpadded.json; then echo "FAIL: padding left"; fail=1; fi
expect 0 "" "$BIN" data check unpadded.json
exit $fail
