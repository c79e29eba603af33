#!/usr/bin/env bash
# The shipped models drive their agents end to end: on the default benchmark (the vocabulary
# the models were trained on), `eval --agent etpnav|cwp|gridmm --safe-vln full` runs three
# episodes with the learned planner or policy (no fallback to the teacher) and writes them.
set -u
BIN=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
"$BIN" gen benchmark --out bench --no-progress >/dev/null || exit 1
for agent in etpnav cwp gridmm; do
  if ! "$BIN" eval --agent "$agent" --planner learned --safe-vln full --split val_unseen \
      --data-dir bench --max-episodes 3 --out "$agent" >"$agent.log" 2>&1; then
    echo "FAIL: eval --agent $agent"; tail -3 "$agent.log"; fail=1; continue
  fi
  if [ "$(jq -r .meta.planner_resolved "$agent/metrics.json")" = learned ] &&
     [ "$(jq length "$agent/results.json")" = 3 ]; then
    echo "ok: $agent runs its shipped model"
  else
    echo "FAIL: $agent did not run its learned model on 3 episodes"; fail=1
  fi
done
exit $fail
