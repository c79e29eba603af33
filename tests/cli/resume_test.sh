#!/usr/bin/env bash
# --resume after a real SIGKILL: `eval`, `train waypoint` and `train agent` are killed once some
# episodes / epochs / rounds are on disk, resumed, and must end with the same results as an
# uninterrupted run (wall-clock fields aside). A partial eval directory must never look
# complete, and resuming with another configuration is refused.
set -u
BIN=$1
TMP=$(mktemp -d)
pid=0
# Only a started child is killed: `kill -9 0` would kill this script's whole process group.
trap '[ "$pid" -gt 0 ] && kill -9 "$pid" 2>/dev/null; rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

# kill_when <condition command> <command...>: starts the command, SIGKILLs it as soon as the
# condition holds (polled), fails when it finished first.
kill_when() {
  local cond=$1; shift
  "$@" >killed.out 2>killed.err &
  pid=$!
  while kill -0 $pid 2>/dev/null; do
    if eval "$cond"; then
      kill -9 $pid
      wait $pid 2>/dev/null
      ok "killed: $*"
      return 0
    fi
    sleep 0.05
  done
  bad "finished before it could be killed: $*"
  return 1
}
# Same JSON after deleting the wall-clock fields.
same_json() {
  local filter='walk(if type == "object" then del(.seconds, .threads, .decision_ms_median,
    .sensor_ms_median, .decision_ms_total, .rollout_seconds, .train_seconds, .decision_ms, .episodes_per_second, .peak_memory_mib,
    .git_commit, .["--threads"], .["--resume"], .["--out"]) else . end)'
  diff <(jq -S "$filter" "$1") <(jq -S "$filter" "$2") >/dev/null
}
lines() { [ -f "$1" ] && wc -l <"$1" || echo 0; }

"$BIN" gen benchmark --out data/benchmark --seed 5 --houses-train 2 --houses-val-unseen 1 \
  --houses-test 1 --paths-train 2 --paths-val-seen 1 --paths-unseen 4 --no-tiny --no-progress \
  >/dev/null 2>gen.err || { cat gen.err; exit 1; }

# --- eval
# The small benchmark's vocabulary is not the learned planner's, so the teacher plans here.
EV="$BIN eval --agent etpnav --planner teacher --safe-vln full --dynamic 0.1 --dynamic-mode logical --json"
$EV --threads 1 --out ref >/dev/null 2>ref.err || { cat ref.err; exit 1; }
kill_when '[ "$(lines part/episodes.jsonl)" -ge 3 ]' $EV --threads 1 --out part
[ -e part/metrics.json ] || [ -e part/results.json ] && bad "a killed eval looks complete"
printf '{"episode_id": 99, "scene' >>part/episodes.jsonl  # a line torn by the kill
$EV --threads 2 --out part --seed 9 --resume >/dev/null 2>err.txt
[ $? -eq 2 ] && [ "$(grep -c . err.txt)" -eq 1 ] && grep -q "seed" err.txt &&
  ok "resume with another config refused: $(cat err.txt)" || bad "config change: $(cat err.txt)"
$EV --threads 2 --out part --resume >/dev/null 2>resume.err || { bad "eval resume"; cat resume.err; }
grep -q "already finished" resume.err || bad "eval resume did not resume"
cmp -s ref/metrics.csv part/metrics.csv && ok "eval metrics.csv identical" ||
  bad "eval metrics.csv differs"
[ -s ref/trajectories.jsonl ] && cmp -s ref/trajectories.jsonl part/trajectories.jsonl &&
  ok "eval trajectories.jsonl byte-identical" || bad "eval trajectories.jsonl differs"
same_json ref/results.json part/results.json && same_json ref/metrics.json part/metrics.json &&
  ok "eval results.json and metrics.json identical" || bad "eval JSON differs"

# --- train waypoint
TW="$BIN train waypoint --generate --houses-train 2 --houses-val 1 --resolution 16 --yaws 1
  --encoder-channels 4 8 --embedding 16 --d-model 16 --heads 2 --layers 1 --ff 32 --batch 8
  --epochs 14 --pretrain-epochs 2 --loss ce --beyond-weight 0.1 --threads 1 --no-progress
  --cache-dir cache"
$TW --out wref >/dev/null 2>wref.err || { cat wref.err; exit 1; }
kill_when '[ -f wpart/state.json ] && [ "$(jq .steps_done wpart/state.json 2>/dev/null)" -ge 4 ]' \
  $TW --out wpart
$TW --out wpart --lr 0.01 --resume >/dev/null 2>err.txt
[ $? -eq 2 ] && grep -q "config.lr" err.txt && ok "refused: $(cat err.txt)" ||
  bad "waypoint config change: $(cat err.txt)"
$TW --out wpart --resume >/dev/null 2>wres.err || { bad "waypoint resume"; cat wres.err; }
grep -q "resuming after epoch" wres.err || bad "train waypoint did not resume"
cmp -s wref/best.ckpt wpart/best.ckpt && cmp -s wref/last.ckpt wpart/last.ckpt &&
  ok "waypoint best.ckpt and last.ckpt bit-identical" || bad "waypoint checkpoints differ"
same_json wref/train_log.json wpart/train_log.json && ok "waypoint train_log identical" ||
  bad "waypoint train_log differs"

# --- train agent
TA="$BIN train agent --data-dir data/benchmark --waypoints geometric --rounds 3
  --epochs-per-round 1 --max-train-episodes 4 --episodes-per-round 2 --val-episodes 2
  --rgb-epochs 1 --rgb-max-houses 1 --rgb-panoramas 1 --rgb-views 2 --d-model 32 --threads 1
  --no-progress"
$TA --out aref >/dev/null 2>aref.err || { cat aref.err; exit 1; }
kill_when '[ -f apart/state.json ] && [ "$(jq .steps_done apart/state.json 2>/dev/null)" -ge 1 ]' \
  $TA --out apart
$TA --out apart --resume >/dev/null 2>ares.err || { bad "agent resume"; cat ares.err; }
cmp -s aref/best.ckpt apart/best.ckpt && cmp -s aref/last.ckpt apart/last.ckpt &&
  ok "planner best.ckpt and last.ckpt bit-identical" || bad "planner checkpoints differ"
same_json aref/train_log.json apart/train_log.json && ok "planner train_log identical" ||
  bad "planner train_log differs"

exit $fail
