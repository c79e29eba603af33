#!/usr/bin/env bash
# `safevln experiments jps|delta|all` on a few episodes of the default benchmark (the learned
# planner's vocabulary): tables, CSV and results.json with the paper's values and computed
# claims whose verdict follows their CI; a second call reuses every cached run and prints the
# same; the delta figure is a real PNG and SVG; bad input exits 2 before anything is written.
set -u
BIN=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
"$BIN" gen benchmark --out bench --no-progress >/dev/null || exit 1
E=(--data-dir bench --max-episodes 24 --threads 2 --cache runs --no-progress)

"$BIN" experiments jps "${E[@]}" --out jps --json >jps.json 2>jps.err || { cat jps.err; exit 1; }
if [ -s jps/table.md ] && [ -s jps/table.csv ] && cmp -s <(jq -S '{rows, claims}' jps.json) \
     <(jq -S '{rows, claims}' jps/results.json); then
  ok "jps: table.md, table.csv and results.json (the --json output)"
else
  bad "jps outputs"
fi
# The paper's JPS row stands beside ours; the time ratio is a finding.
[ "$(jq '.rows[1].paper_sr' jps/results.json)" = 44.8 ] && ok "paper values beside ours" ||
  bad "paper_sr of ETPNav w/ JPS: $(jq '.rows[1].paper_sr' jps/results.json)"
grep -q "ETPNav w/ JPS / Safe-VLN: [0-9.]*x (the paper: 8x)" jps/table.md && ok "time ratio" ||
  bad "no time-ratio finding"
# Every claim's verdict follows its CI: "lower" iff the CI's upper end is below 0, etc.
wrong=$(jq '[.claims[] | select(
  (.expect == "lower" and ((.ci[1] < 0) != .reproduced)) or
  (.expect == "higher" and ((.ci[0] > 0) != .reproduced)) or
  (.expect == "not lower" and ((.ci[1] >= 0) != .reproduced)))] | length' jps/results.json)
[ "$wrong" = 0 ] && [ "$(jq '.claims | length' jps/results.json)" = 5 ] &&
  ok "5 claims, each verdict from its CI" || bad "$wrong claims disagree with their CI"
# The table's SR is the mean of the cached run's per-episode success.
run_dir=$(ls -d runs/etpnav_full_*/ | head -1)
sr=$(jq '[.[] | .success] | add / length * 100' "$run_dir/results.json")
[ "$(jq -n --argjson a "$sr" --argjson b "$(jq '.rows[2].sr' jps/results.json)" '($a - $b) | fabs < 1e-9')" = true ] &&
  ok "SR is the mean of the per-episode results" || bad "SR $sr vs the table's"

"$BIN" experiments jps "${E[@]}" --out jps2 --json >jps2.json 2>jps2.err
if cmp -s jps.json jps2.json && grep -q "0 runs computed, 3 reused" jps2.err; then
  ok "a second call reuses its 3 runs and prints the same"
else
  bad "second call: $(tail -1 jps2.err)"
fi

"$BIN" experiments delta "${E[@]}" --out delta >/dev/null 2>delta.err || { cat delta.err; exit 1; }
if [ "$(head -c 8 delta/delta.png | od -An -tx1 | tr -d ' \n')" = 89504e470d0a1a0a ] &&
   grep -q "<svg" delta/delta.svg && [ "$(jq '.rows | length' delta/results.json)" = 7 ] &&
   grep -q "2 reused" delta.err; then
  ok "delta: 7 rows, PNG and SVG figure, the runs jps made reused"
else
  bad "delta outputs: $(tail -1 delta.err)"
fi

# The ablation: 12 rows (3 trained planners x 4 validation modes), each column read from its
# split's static or dynamic run; here the three planners are the shipped one.
MODELS=$(cd "$(dirname "$BIN")/../../models" && pwd)
mkdir -p abl && for p in m r mr; do ln -s "$MODELS/agent" abl/$p; done
"$BIN" experiments ablation --data-dir bench --max-episodes 6 --threads 2 --cache runs \
  --no-progress --ablation-models abl --out ablation >/dev/null 2>abl.err || { cat abl.err; exit 1; }
run_of() { jq -r --arg n "$1" '.runs[$n] | .agent_model' ablation/results.json; }
seen_dyn=$(ls -d runs/abl_mr_full_dyn_val_seen_*/ | head -1)
dcsr=$(jq '[.[] | .success] | add / length * 100' "$seen_dyn/results.json")
if [ "$(jq '.rows | length' ablation/results.json)" = 12 ] &&
   [ "$(jq '.claims | length' ablation/results.json)" = 8 ] &&
   [ "$(jq -r '.rows[11] | [."train M", ."train R", ."val M", ."val R"] | join("")' ablation/results.json)" = xxxx ] &&
   [ "$(jq -n --argjson a "$dcsr" --argjson b "$(jq '.rows[11].dcsr_seen' ablation/results.json)" '($a - $b) | fabs < 1e-9')" = true ] &&
   [ "$(run_of abl_m_off)" = abl/m ]; then
  ok "ablation: 12 rows, 8 claims, D-C SR from the dynamic val_seen run"
else
  bad "ablation outputs: $(tail -1 abl.err)"
fi
mkdir -p empty
"$BIN" experiments ablation --data-dir bench --ablation-models empty --out bad2 >/dev/null 2>bad.err
[ $? -eq 2 ] && grep -q "empty/m/planner.ckpt: --ablation-models" bad.err && [ ! -e bad2 ] &&
  ok "missing ablation planners refused" || bad "missing ablation planners: $(cat bad.err)"

# Bad input: exit 2, one line, nothing written.
"$BIN" experiments lidar --data-dir bench --split nope --out bad --cache badruns >/dev/null 2>bad.err
rc=$?
if [ $rc -eq 2 ] && [ "$(wc -l <bad.err)" = 1 ] && grep -q "error: bench/nope" bad.err &&
   [ ! -e bad ] && [ ! -e badruns ]; then
  ok "unknown split: exit 2, $(cat bad.err)"
else
  bad "unknown split: rc=$rc $(cat bad.err)"
fi
"$BIN" experiments delta --max-episodes 0 --out bad >/dev/null 2>bad.err
[ $? -eq 2 ] && [ ! -e bad ] && ok "--max-episodes 0 refused" || bad "--max-episodes 0: $(cat bad.err)"
exit $fail
