#!/usr/bin/env bash
# mpirun -np 2 against one process: `gen benchmark` writes the same files (manifest timing
# aside), `eval`, `demo` and `experiments table1` the same per-episode results (decision and
# sensor times aside) and the same trajectories; an MPI eval killed part-way resumes as one
# process; a rank that fails ends the job with its exit code and no complete-looking output;
# `train waypoint` and `train agent` train data-parallel and resume as one process.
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
strip='with_entries(.value |= del(.decision_ms_median, .sensor_ms_median, .decision_ms_total))'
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
"${MPI[@]}" "$BIN" lidar --help >/dev/null 2>&1
"${MPI[@]}" "$BIN" grid --help >/dev/null 2>&1
"${MPI[@]}" "$BIN" train cwp --data-dir one --out cwp >cwp.out 2>&1
rc=$?
if [ "$rc" -eq 2 ] && grep -q "runs as one process" cwp.out && [ ! -e cwp ]; then
  ok "train cwp under mpirun: refused"
else
  bad "train cwp under mpirun: rc=$rc"; cat cwp.out
fi

# demo and experiments: every run spread over the ranks, rank 0 writes the same files.
DEMO=(demo --data-dir one --dynamic 0 --cspace-mask none --pictures 1 --threads 1)
"$BIN" "${DEMO[@]}" --out d1 >/dev/null 2>&1 || exit 1
"${MPI[@]}" "$BIN" "${DEMO[@]}" --out d2 >d2.out 2>&1 || { cat d2.out; exit 1; }
same=1
for run in off full; do
  cmp -s <(jq -S "$strip" d1/$run/results.json) <(jq -S "$strip" d2/$run/results.json) || same=0
  cmp -s d1/$run/trajectories.jsonl d2/$run/trajectories.jsonl || same=0
done
if [ $same = 1 ] && [ -s d2/table.md ] && cmp -s d1/episode_*_off.png d2/episode_*_off.png; then
  ok "demo: 2 ranks give the runs and pictures of 1 process"
else
  bad "demo differs between 1 and 2 ranks"
fi
# Table I needs the learned planner's vocabulary: the default benchmark (generated on 2 ranks,
# which writes the files of 1 process, as checked above); 100 episodes span several scenes.
"${MPI[@]}" "$BIN" gen benchmark --out bench --no-progress >/dev/null 2>&1 || exit 1
T1=(experiments table1 --agents etpnav --data-dir bench --max-episodes 100 --dynamic 0
    --threads 1)
"$BIN" "${T1[@]}" --out t1 --cache c1 --json >t1.json 2>/dev/null || exit 1
"${MPI[@]}" "$BIN" "${T1[@]}" --out t2 --cache c2 --json >t2.json 2>t2.err || { cat t2.err; exit 1; }
nodms='del(.rows[].decision_ms)'
if cmp -s <(jq -S "$nodms" t1.json) <(jq -S "$nodms" t2.json) && grep -q "2 runs computed" t2.err; then
  ok "experiments table1: 2 ranks give the table of 1 process"
else
  bad "experiments table1 differs between 1 and 2 ranks"
fi
"${MPI[@]}" "$BIN" "${T1[@]}" --out t3 --cache c2 --json >t3.json 2>t3.err
if cmp -s t2.json t3.json && grep -q "0 runs computed, 2 reused" t3.err; then
  ok "experiments table1 on 2 ranks reuses its cached runs"
else
  bad "experiments table1 on 2 ranks did not reuse its cache"; cat t3.err
fi

# train waypoint: data-parallel on 2 ranks follows 1 process within float rounding (the
# batches' gradients are summed over the ranks), and a 2-rank run resumes as 1 process.
TW=(train waypoint --generate --houses-train 2 --houses-val 1 --resolution 16 --yaws 1
    --encoder-channels 4 8 --embedding 16 --d-model 16 --heads 2 --layers 1 --ff 32 --batch 8
    --pretrain-epochs 1 --loss ce --beyond-weight 0.1 --threads 1 --no-progress --cache-dir wc)
"$BIN" "${TW[@]}" --epochs 4 --out w1 >/dev/null 2>w1.err || { cat w1.err; exit 1; }
"${MPI[@]}" "$BIN" "${TW[@]}" --epochs 4 --out w2 --stop-after-epochs 3 >w2.out 2>&1 ||
  { cat w2.out; exit 1; }
"$BIN" "${TW[@]}" --epochs 4 --out w2 --resume >/dev/null 2>w2r.err || { cat w2r.err; exit 1; }
close=$(jq -n --slurpfile a w1/train_log.json --slurpfile b w2/train_log.json '
  [$a[0].epochs, $b[0].epochs] | transpose | map(
    ((.[0].train_loss - .[1].train_loss) | fabs) / .[0].train_loss,
    ((.[0].val_loss - .[1].val_loss) | fabs) / .[0].val_loss) | max')
if [ "$(jq '.epochs | length' w2/train_log.json)" = 5 ] && grep -q "resuming after epoch 3" w2r.err &&
   awk -v c="$close" 'BEGIN { exit !(c < 1e-5) }'; then
  ok "train waypoint: 2 ranks (resumed as 1) follow 1 process (max relative loss difference $close)"
else
  bad "train waypoint on 2 ranks: losses differ by $close"
fi

# train agent: rollouts split by scene and batches by rank; rank 0 writes; resumes as 1 process.
TA=(train agent --data-dir one --waypoints geometric --epochs-per-round 1 --max-train-episodes 6
    --episodes-per-round 4 --val-episodes 2 --rgb-epochs 1 --rgb-max-houses 1 --rgb-panoramas 1
    --rgb-views 2 --d-model 32 --threads 1 --no-progress)
"$BIN" "${TA[@]}" --rounds 2 --out a1 >/dev/null 2>a1.err || { cat a1.err; exit 1; }
"${MPI[@]}" "$BIN" "${TA[@]}" --rounds 2 --out a2 --stop-after-rounds 1 >a2.out 2>&1 ||
  { cat a2.out; exit 1; }
"$BIN" "${TA[@]}" --rounds 2 --out a2 --resume >/dev/null 2>a2r.err || { cat a2r.err; exit 1; }
if cmp -s a1/buffer_0.bin a2/buffer_0.bin &&
   cmp -s <(jq .log a1/rgb_log.json) <(jq .log a2/rgb_log.json) &&
   [ "$(jq length a2/train_log.json)" = 2 ] &&
   [ "$(jq '.[0].rollout_samples' a1/train_log.json)" = "$(jq '.[0].rollout_samples' a2/train_log.json)" ]; then
  ok "train agent: 2 ranks collect the rollouts of 1 process and resume as 1 process"
else
  bad "train agent on 2 ranks differs from 1 process"
fi
exit $fail
