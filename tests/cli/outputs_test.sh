#!/usr/bin/env bash
# Where eval and the training commands write: default eval directories that never replace
# another run's results, model and data hashes beside the results, and output paths and whole
# training configurations checked before any work (exit 2, one line naming the flag, nothing
# written).
set -u
BIN=$1
REPO=$(cd "$(dirname "$0")/../.." && pwd)
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

"$BIN" gen benchmark --out data/benchmark --seed 3 --houses-train 1 --houses-val-unseen 1 \
  --houses-test 1 --paths-train 2 --paths-val-seen 1 --paths-unseen 2 --no-tiny --no-progress \
  >/dev/null 2>gen.err || { cat gen.err; exit 1; }

# Two default runs of the same configuration: the second lands beside the first, which stays
# untouched.
"$BIN" eval --agent oracle --json >run1.json 2>/dev/null || bad "oracle eval 1"
first=out/eval/val_unseen_oracle_seed1
sum1=$(sha256sum "$first/results.json")
"$BIN" eval --agent oracle --json >run2.json 2>/dev/null || bad "oracle eval 2"
if [ -f "$first-2/metrics.json" ] && [ "$(sha256sum "$first/results.json")" = "$sum1" ]; then
  ok "second default run wrote $first-2, the first is unchanged"
else
  bad "second default run: $(ls out/eval)"
fi
cmp -s "$first/metrics.csv" "$first-2/metrics.csv" || bad "same configuration, different metrics"
# Settings that change results give different default names.
"$BIN" eval --agent oracle --seed 4 --max-episodes 2 --json >/dev/null 2>&1 || bad "seed 4"
[ -f out/eval/val_unseen_oracle_seed4_max2/metrics.json ] && ok "seed and max-episodes named" ||
  bad "seed 4 default dir: $(ls out/eval)"
# The small benchmark's vocabulary is not the learned planner's, so the teacher plans here.
for mode in off full; do
  "$BIN" eval --agent etpnav --planner teacher --safe-vln $mode --max-episodes 1 --threads 1 --json \
    >/dev/null 2>"etp_$mode.err" || { bad "etpnav $mode"; cat "etp_$mode.err"; }
done
off=out/eval/val_unseen_etpnav_off_teacher_seed1_max1
full=out/eval/val_unseen_etpnav_full_teacher_seed1_max1
[ -f $off/metrics.json ] && [ -f $full/metrics.json ] && ok "safe-vln off and full apart" ||
  bad "etpnav default dirs: $(ls out/eval)"

# The recorded configuration holds the hashes of the files read.
want=$(sha256sum data/benchmark/val_unseen/val_unseen.json.gz | cut -d' ' -f1)
got=$(jq -r .meta.episodes_sha256 "$first/metrics.json")
[ "$got" = "$want" ] && ok "episode file hash recorded" || bad "episodes_sha256 $got != $want"
want=$(sha256sum "$REPO/models/waypoint/waypoint.ckpt" | cut -d' ' -f1)
got=$(jq -r .meta.waypoint_model_sha256 $full/metrics.json)
[ "$got" = "$want" ] && ok "waypoint model hash recorded" || bad "waypoint hash $got != $want"
want=$(sha256sum "$REPO/models/agent/planner.ckpt" | cut -d' ' -f1)
got=$(jq -r '.meta.agent_model_sha256["planner.ckpt"]' $full/metrics.json)
[ "$got" = "$want" ] && ok "planner hash recorded" || bad "planner hash $got != $want"

# expect_error <needle> <path that must not exist afterwards> <command...>
expect_error() {
  local needle=$1 left=$2; shift 2
  "$@" >out.txt 2>err.txt
  local rc=$? lines
  lines=$(grep -c . err.txt)
  if [ $rc -ne 2 ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$needle" err.txt || [ -e "$left" ]; then
    bad "rc=$rc, $lines lines, want '$needle', $left $([ -e "$left" ] && echo exists): $*"
    cat err.txt
  else
    ok "$(cat err.txt)"
  fi
}
touch afile
expect_error "--out" afile/x "$BIN" eval --agent oracle --out afile/x
expect_error "--out" out/eval/none "$BIN" eval --agent oracle --out afile

TA0="$BIN train agent --data-dir data/benchmark --waypoints geometric --no-progress"
TA="$TA0 --out ta"
expect_error "--rounds" ta $TA --rounds 0
expect_error "--epochs-per-round" ta $TA --epochs-per-round 0
expect_error "--lr" ta $TA --lr 0
expect_error "--teacher-prob" ta $TA --teacher-prob 2
expect_error "--val-episodes" ta $TA --val-episodes -1
expect_error "--rgb-epochs" ta $TA --rgb-epochs -1
expect_error "--threads" ta $TA --threads 0
expect_error "--train-splits" ta $TA --train-splits train,nosuch
expect_error "--export" ta $TA --export afile
expect_error "--out" ta $TA0 --out afile/x

TW0="$BIN train waypoint --generate --houses-val 1 --no-progress --out tw"
TW="$TW0 --houses-train 1 --cache-dir cache"
expect_error "--epochs" tw $TW --epochs 0
expect_error "--batch" tw $TW --batch 0
expect_error "--lr" tw $TW --lr -1
expect_error "--threads" tw $TW --threads 0
expect_error "--yaws" tw $TW --yaws 0
expect_error "--resolution" tw $TW --resolution 8
expect_error "--heads" tw $TW --heads 3
expect_error "--loss" tw $TW --loss l1
expect_error "--houses-train" tw $TW0 --cache-dir cache --houses-train 0
expect_error "--export" tw $TW --export afile
expect_error "--cache-dir" tw $TW0 --houses-train 1 --cache-dir afile/c
[ -e cache ] && bad "a failed train waypoint left its cache dir"

exit $fail
