#!/usr/bin/env bash
# mpirun -np 2 against one process: `gen benchmark` writes the same files (manifest timing
# aside) and `eval` the same per-episode results (decision and sensor times aside) and the same
# trajectories; an MPI eval killed part-way resumes as one process; a rank that fails ends the
# job with its exit code and no complete-looking output.
set -u
BIN=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
if ! command -v mpirun >/dev/null; then echo "FAIL: mpirun not found (openmpi-bin)"; exit 1; fi
MPI=(mpirun --oversubscribe -np 2)
[ "$(id -u)" -eq 0 ] && MPI=(mpirun --allow-run-as-root --oversubscribe -np 2)

GEN=(gen benchmark --houses-train 2 --houses-val-unseen 2 --houses-test 1 --no-progress)
"$BIN" "${GEN[@]}" --out one >/dev/null || exit 1
"${MPI[@]}" "$BIN" "${GEN[@]}" --out two >gen2.out 2>&1 || { cat gen2.out; exit 1; }
if diff -r -x manifest.json one two >/dev/null &&
   diff <(jq 'del(.timing)' one/manifest.json) <(jq 'del(.timing)' two/manifest.json) >/dev/null; then
  ok "gen benchmark: 2 ranks write the files of 1 process"
else
  bad "gen benchmark differs between 1 and 2 ranks"
fi

# Two val_unseen houses (90 episodes): each rank gets one scene.
EVAL=(eval --split val_unseen --data-dir one --agent etpnav --planner teacher --safe-vln full
      --threads 1)
"$BIN" "${EVAL[@]}" --out e1 >/dev/null 2>&1 || exit 1
"${MPI[@]}" "$BIN" "${EVAL[@]}" --out e2 >e2.out 2>&1 || { cat e2.out; exit 1; }
strip='with_entries(.value |= del(.decision_ms_median, .sensor_ms_median))'
if cmp -s <(jq -S "$strip" e1/results.json) <(jq -S "$strip" e2/results.json) &&
   cmp -s e1/trajectories.jsonl e2/trajectories.jsonl &&
   [ "$(jq .meta.ranks e2/metrics.json)" = 2 ] &&
   [ "$(jq 'length' e2/results.json)" = "$(jq 'length' e1/results.json)" ]; then
  ok "eval: 2 ranks give the per-episode results of 1 process"
else
  bad "eval differs between 1 and 2 ranks"
fi
if ls e2/episodes.rank* >/dev/null 2>&1; then bad "rank journals left in a finished run"; fi
if [ "$(wc -l < e2/episodes.jsonl)" -ne "$(jq 'length' e1/results.json)" ]; then
  bad "rank 0's journal lacks episodes"
fi

# A killed MPI run: no metrics.json; it resumes as one process with the same results.
"${MPI[@]}" "$BIN" "${EVAL[@]}" --out e3 >e3.out 2>&1 &
job=$!
for _ in $(seq 1 600); do
  [ "$(cat e3/episodes*.jsonl 2>/dev/null | wc -l)" -ge 6 ] && break
  sleep 0.05
done
pkill -9 -f "safevln eval --split val_unseen --data-dir one" 2>/dev/null
wait $job 2>/dev/null
if [ -e e3/metrics.json ]; then
  bad "a killed MPI run left metrics.json"
else
  ok "killed MPI eval: no metrics.json"
fi
"$BIN" "${EVAL[@]}" --out e3 --resume >/dev/null 2>e3.err || { cat e3.err; bad "resume failed"; }
if cmp -s <(jq -S "$strip" e1/results.json) <(jq -S "$strip" e3/results.json); then
  ok "a killed 2-rank run resumes as 1 process to the same results"
else
  bad "resumed results differ"
fi

# Bad input on every rank: exit 2 from mpirun, the one-line error, nothing written.
"${MPI[@]}" "$BIN" eval --split nope --data-dir one --out bad >bad.out 2>&1
rc=$?
if [ "$rc" -eq 2 ] && grep -q "error: one/nope/nope.json.gz: --split" bad.out && [ ! -e bad ]; then
  ok "bad input under mpirun: exit 2 and the one-line error"
else
  bad "bad input under mpirun: rc=$rc"; cat bad.out
fi
# A command that does not split its work refuses to run on every rank.
"${MPI[@]}" "$BIN" demo --out demo >demo.out 2>&1
rc=$?
if [ "$rc" -eq 2 ] && grep -q "runs as one process" demo.out && [ ! -e demo ]; then
  ok "demo under mpirun: refused"
else
  bad "demo under mpirun: rc=$rc"; cat demo.out
fi
exit $fail
