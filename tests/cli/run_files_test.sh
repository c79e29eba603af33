#!/usr/bin/env bash
# The files an eval run writes, read back: trajectories.jsonl agrees with results.json (one
# step per action, the path length of its positions, its collisions, the episode's start),
# the human table prints the JSON's fractions in percent, the configuration records every
# flag, the commit and the hashes, throughput and peak memory are reported, and no file holds
# a NaN or an infinity.
set -u
BIN=$1
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }

"$BIN" gen benchmark --out data/benchmark --seed 3 --houses-train 1 --houses-val-unseen 1 \
  --houses-test 1 --paths-train 2 --paths-val-seen 1 --paths-unseen 3 --no-tiny --no-progress \
  >/dev/null 2>gen.err || { cat gen.err; exit 1; }
gunzip -c data/benchmark/val_unseen/val_unseen.json.gz > episodes.json

# check_trajectories <run dir>: every invariant between trajectories.jsonl, results.json and
# the episode file, per episode.
check_trajectories() {
  local dir=$1
  [ -s "$dir/trajectories.jsonl" ] || { bad "$dir: no trajectories.jsonl"; return; }
  local n_lines n_results
  n_lines=$(grep -c . "$dir/trajectories.jsonl")
  n_results=$(jq 'length' "$dir/results.json")
  [ "$n_lines" -eq "$n_results" ] || bad "$dir: $n_lines trajectories, $n_results results"
  local problems
  problems=$(jq -n -r --slurpfile res "$dir/results.json" --slurpfile eps episodes.json '
    def dist($a; $b): [range(0; 3) | ($a[.] - $b[.]) * ($a[.] - $b[.])] | add | sqrt;
    ($eps[0].episodes | map({(.episode_id | tostring): .start_position}) | add) as $start
    | inputs
    | . as $t
    | ($res[0][$t.episode_id | tostring]) as $r
    | ([$t.steps[].position] + [$t.final.position]) as $p
    | ([range(1; $p | length) | dist($p[. - 1]; $p[.])] | add // 0) as $len
    | [ (if ($t.steps | length) != $r.steps_taken then "steps \($t.steps | length) != steps_taken \($r.steps_taken)" else empty end),
        (if (($len - $r.path_length) | fabs) > 1e-4 then "path length \($len) != \($r.path_length)" else empty end),
        (if ([$t.steps[] | select(.collided)] | length) != $r.collisions then "collided count != collisions \($r.collisions)" else empty end),
        (if dist($p[0]; $start[$t.episode_id | tostring]) > 1e-5 then "first position \($p[0]) != start" else empty end),
        (if [$t.steps | to_entries[] | select(.key != .value.t)] | length > 0 then "t not 0, 1, ..." else empty end),
        (if ($t.steps | length) > 0 and $t.steps[-1].action != "STOP" and $r.steps_taken < 500 then "last action \($t.steps[-1].action) without reaching the action limit" else empty end) ]
    | .[] | "episode \($t.episode_id): \(.)"' "$dir/trajectories.jsonl")
  if [ -n "$problems" ]; then bad "$dir trajectories: $problems"; else
    ok "$dir: $n_lines trajectories agree with results.json and the episode starts"; fi
}

EV="$BIN eval --agent etpnav --planner teacher --threads 1"
$EV --safe-vln full --dynamic 0.3 --dynamic-mode logical --out full >full.out 2>full.err ||
  { bad "eval full"; cat full.err; }
"$BIN" eval --agent random --out random >random.out 2>random.err || { bad "eval random"; cat random.err; }
check_trajectories full
check_trajectories random
events=$(jq -r '.steps[].event // empty' full/trajectories.jsonl | tr '+' '\n' | sort -u | tr '\n' ' ')
case "$events" in *decision*) ok "agent events recorded: $events" ;; *) bad "no decision events: $events" ;; esac

# The table in percent, the JSON in fractions (x100, rounded to the table's one decimal).
sr_json=$(jq '.aggregate.success * 100' full/metrics.json)
sr_table=$(awk -F'|' '/^\| run \| TL/ { getline; getline; print $6; exit }' full/table.md | tr -d ' ')
if awk -v a="$sr_json" -v b="$sr_table" 'BEGIN { exit !((a - b) < 0.051 && (b - a) < 0.051) }'; then
  ok "table SR $sr_table % = metrics.json success $sr_json / 100"
else
  bad "table SR '$sr_table' vs metrics.json success x100 '$sr_json'"
fi
grep -q "SR (%)" full/table.md || bad "table header without (%)"

# Configuration: every flag after defaults, the commit, hashes; throughput and memory.
for key in '.meta.flags["--seed"]' '.meta.flags["--mask"]' '.meta.flags["--safe-vln"]' \
  '.meta.git_commit' '.meta.episodes_sha256' '.episodes_per_second' '.peak_memory_mib'; do
  v=$(jq -r "$key" full/metrics.json)
  [ -n "$v" ] && [ "$v" != null ] && ok "metrics.json $key = $v" || bad "metrics.json $key missing"
done
[ "$(jq -r '.meta.flags["--seed"]' full/metrics.json)" = 1 ] || bad "--seed default is not 1"
[ "$(jq -r '.meta.flags["--safe-vln"]' full/metrics.json)" = full ] || bad "--safe-vln not recorded"
grep -q "episodes/s, peak memory [0-9]* MiB" full.out && ok "throughput and memory printed" ||
  bad "no throughput / memory line: $(tail -1 full.out)"

# No NaN or infinity anywhere.
if grep -l -i -E '(^|[^a-z_])(-?nan|-?inf(inity)?)([^a-z_]|$)' full/* random/* 2>/dev/null; then
  bad "a NaN or infinity in the files above"
else
  ok "no NaN or inf in any output file"
fi
exit $fail
