#!/usr/bin/env bash
# Bad input through the real CLI: each case must exit non-zero with exactly one line on stderr
# that names the offending file, and must leave no output file behind.
set -u
BIN=$1
DATA=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0

expect_error() {  # expect_error <needle-in-message> <command...>
  local needle=$1; shift
  "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  local lines
  lines=$(grep -c . "$TMP/err")
  if [ $rc -eq 0 ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$needle" "$TMP/err"; then
    echo "FAIL (rc=$rc, $lines stderr lines, want '$needle'): $*"; cat "$TMP/err"; fail=1
  else
    echo "ok: $(cat "$TMP/err")"
  fi
}

# Truncated GLB.
head -c 5000 "$DATA/scenes/simple_room.glb" > "$TMP/trunc.glb"
expect_error "trunc.glb" "$BIN" scene info "$TMP/trunc.glb"
# Garbage OBJ.
printf 'v 0 0 zero\nf 1 2 3\n' > "$TMP/bad.obj"
expect_error "bad.obj" "$BIN" scene info "$TMP/bad.obj"
# NaN vertex.
printf 'v 0 0 0\nv nan 0 0\nv 0 0 1\nf 1 2 3\n' > "$TMP/nan.obj"
expect_error "nan.obj" "$BIN" scene info "$TMP/nan.obj"
# A mesh with no walkable floor (one vertical wall).
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$TMP/wall.obj"
expect_error "no navigable area" "$BIN" scene info "$TMP/wall.obj"
# A .navmesh with a wrong magic beside a valid scene.
cp "$DATA/scenes/simple_room.glb" "$TMP/room.glb"
head -c 200 /dev/zero | tr '\0' 'x' > "$TMP/room.navmesh"
expect_error "room.navmesh: magic" "$BIN" scene info "$TMP/room.glb" --up y
# A generated house whose .navmesh keeps its magic and sizes but has damaged tile counts
# (polyCount's low bytes): named, not handed to Detour.
"$BIN" gen houses --count 1 --no-png --quiet --out "$TMP/h" >/dev/null
printf '\xff\xff' | dd of="$TMP/h/house_000/house_000.navmesh" bs=1 seek=76 conv=notrunc 2>/dev/null
expect_error "house_000.navmesh: tile 0: damaged Detour tile data" \
  "$BIN" scene info "$TMP/h/house_000/house_000.ply"
# A directory where a file is expected.
expect_error "$TMP: is a directory" "$BIN" data check "$TMP"
expect_error "is a directory" "$BIN" scene info "$TMP/h"
# Truncated gzip episode file and a malformed episode.
head -c 20000 "$DATA/r2r-ce/val_unseen.json.gz" > "$TMP/val.json.gz"
expect_error "val.json.gz" "$BIN" data check "$TMP/val.json.gz"
# The real file with episode index 3's start_rotation cut to 3 numbers: the error names the
# file, the episode and the field.
gunzip -c "$DATA/r2r-ce/val_unseen.json.gz" |
  sed -E '0,/"start_rotation": \[[^],]*, /s//"start_rotation": [/' > "$TMP/ep.json"
expect_error "start_rotation" "$BIN" eval --episodes "$TMP/ep.json" --scenes-dir "$TMP"
# A map with ragged rows.
printf 'type octile\nheight 2\nwidth 3\nmap\n...\n..\n' > "$TMP/bad.map"
printf 'version 1\n' > "$TMP/bad.scen"
expect_error "bad.map" "$BIN" grid solve "$TMP/bad.map" "$TMP/bad.scen"
# Bad option values name the option (no data needed: they fail before anything is loaded).
expect_error "bad clearance" "$BIN" eval waypoint --data-dir "$TMP" --mask "2d@1.0,c=x" --out "$TMP/wp"
expect_error "--mask: bad clearance" "$BIN" eval --agent etpnav --mask "2d,c=-1" --data-dir "$TMP"
expect_error "--mask: none, but --safe-vln mask|full" "$BIN" eval --agent etpnav --safe-vln full --mask none --data-dir "$TMP"
expect_error "--mask: '3d@1.0': a real scan gives only the 2-D mask" "$BIN" lidar waypoints "$DATA/lidar/carmen/intel-corrected.log.gz" --mask 3d@1.0 --out "$TMP/lw"
expect_error "--mask: 'none': a real scan gives only the 2-D mask" "$BIN" lidar waypoints "$DATA/lidar/carmen/intel-corrected.log.gz" --mask none --out "$TMP/lw"
expect_error "--mask: '2d@1.5': the scan was taken at the robot's LiDAR height" "$BIN" lidar waypoints "$DATA/lidar/carmen/intel-corrected.log.gz" --mask 2d@1.5 --out "$TMP/lw"
expect_error "--cspace-mask" "$BIN" demo --cspace-mask 2d,c=5 --data-dir "$TMP/nobench" --out "$TMP/demo"
if [ -e "$TMP/lw" ] || [ -e "$TMP/nobench" ] || [ -e "$TMP/demo" ]; then echo "FAIL: a refused --mask left output"; fail=1; fi
expect_error "--reselections-per-step" "$BIN" eval --agent etpnav --reselections-per-step -1 --data-dir "$TMP"
expect_error "train/train.json.gz: --train-splits" "$BIN" train agent --data-dir "$TMP" --train-splits train,bogus --out "$TMP/ta"
expect_error "train/train.json.gz: --train-splits" "$BIN" train cwp --data-dir "$TMP" --train-splits train,bogus --out "$TMP/tc"
expect_error "--rounds" "$BIN" train cwp --data-dir "$TMP" --rounds 0 --out "$TMP/tc"
expect_error "--controller: 'jps' is etpnav's" "$BIN" eval --agent cwp --controller jps --data-dir "$TMP"
expect_error "--detour-beyond: etpnav only" "$BIN" eval --agent cwp --detour-beyond 1 --data-dir "$TMP"
expect_error "lacks policy.ckpt; train with \`safevln train cwp\`" "$BIN" eval --agent cwp --planner learned --agent-model "$TMP/nocwp" --data-dir "$TMP"
if [ -e "$TMP/tc" ]; then echo "FAIL: a refused train cwp left output"; fail=1; fi
expect_error "--agents: unknown agent 'bogus'" "$BIN" experiments table1 --agents etpnav,bogus --data-dir "$TMP" --out "$TMP/t1" --cache "$TMP/t1c"
if [ -e "$TMP/t1" ] || [ -e "$TMP/t1c" ]; then echo "FAIL: a refused table1 left output"; fail=1; fi
expect_error "--houses-train-aug" "$BIN" gen benchmark --houses-train-aug -1 --out "$TMP/gb"
expect_error "<input>: --waypoint-logit-scale" "$BIN" eval waypoint --data-dir "$TMP" --waypoint-logit-scale -2 --out "$TMP/wp"
expect_error "<input>: --waypoint-logit-scale" "$BIN" viz heatmap --data-dir "$TMP" --waypoint-logit-scale -1 --out "$TMP/h"
expect_error "--waypoint-logit-scale" "$BIN" eval --agent etpnav --waypoints geometric --waypoint-logit-scale -1 --data-dir "$TMP"
# Calibration: a corrupt checkpoint is named; bad flags fail before anything is rendered or
# written (the shipped model is found beside the executable).
printf 'not a checkpoint' > "$TMP/bad.ckpt"
expect_error "bad.ckpt" "$BIN" calibrate waypoint --method lsq --waypoint-model "$TMP/bad.ckpt" --data-dir "$TMP" --out "$TMP/cal"
expect_error "--method" "$BIN" calibrate waypoint --method bogus --data-dir "$TMP" --out "$TMP/cal"
expect_error "--out" "$BIN" calibrate waypoint --method lsq --data-dir "$TMP"
printf 'x' > "$TMP/plainfile"
expect_error "plainfile" "$BIN" calibrate waypoint --method lsq --data-dir "$TMP" --out "$TMP/plainfile/cal"
if [ -e "$TMP/cal" ]; then echo "FAIL: calibrate left $TMP/cal"; fail=1; fi
# A drop comparison needs dynamic runs of both agents; a truncated results.json is named.
printf '{"1": {"success": 1}}' > "$TMP/a.json"
expect_error "--dynamic-b" "$BIN" compare "$TMP/a.json" "$TMP/a.json" --dynamic-a "$TMP/a.json"
printf '{"1": {"succ' > "$TMP/cut.json"
expect_error "cut.json" "$BIN" compare "$TMP/a.json" "$TMP/a.json" --dynamic-a "$TMP/cut.json" --dynamic-b "$TMP/a.json"
# An ensemble member that is not a model directory: named, and no ensemble is written.
expect_error "$TMP/nomodel/planner.ckpt" "$BIN" train ensemble --members "$TMP/nomodel" --out "$TMP/ens"
if [ -e "$TMP/ens/manifest.json" ]; then echo "FAIL: ensemble manifest written"; fail=1; fi
# LiDAR waypoints: a malformed laser line names the file and the line; a log without laser
# messages and bad values fail before anything is written.
printf 'FLASER 3 1.0 2.0\n' > "$TMP/short.log"
expect_error "short.log: line 1" "$BIN" lidar waypoints "$TMP/short.log" --out "$TMP/lw"
printf 'ODOM 0 0 0 0 0 0 1.0 host 1.0\n' > "$TMP/odom.log"
expect_error "odom.log: laser messages" "$BIN" lidar waypoints "$TMP/odom.log" --out "$TMP/lw"
printf 'FLASER 3 1.0 2.0 1.5 0 0 0 0 0 0 1.0 host 1.0\n' > "$TMP/one.log"
expect_error "--pictures" "$BIN" lidar waypoints "$TMP/one.log" --pictures 5 --out "$TMP/lw"
expect_error "--delta" "$BIN" lidar waypoints "$TMP/one.log" --delta nan --out "$TMP/lw"
expect_error "--robot-radius" "$BIN" lidar waypoints "$TMP/one.log" --robot-radius -1 --out "$TMP/lw"
printf 'FLASER 3 1.0 2.0 1.5 nan 0 0 0 0 0 1.0 host 1.0\n' > "$TMP/nanpose.log"
expect_error "nanpose.log: line 1: laser pose" "$BIN" lidar waypoints "$TMP/nanpose.log" --out "$TMP/lw"
if [ -e "$TMP/lw" ]; then echo "FAIL: lidar waypoints wrote $TMP/lw"; fail=1; fi
# Language options and the language statistics.
expect_error "--instructions: foo not in" "$BIN" eval --instructions foo --out "$TMP/ev"
expect_error "--language: foo not in" "$BIN" gen benchmark --language foo --out "$TMP/gb"
expect_error "missing.json.gz: cannot open" "$BIN" data stats "$TMP/missing.json.gz"
expect_error "is a directory" "$BIN" data stats "$TMP"
zcat "$DATA/r2r-ce/val_unseen.json.gz" | /usr/bin/python3 -c '
import json, sys
d = json.load(sys.stdin)
d["episodes"] = []
json.dump(d, sys.stdout)' > "$TMP/none.json"
expect_error "none.json: episodes: no instructions" "$BIN" data stats "$TMP/none.json"
if [ -e "$TMP/ev" ] || [ -e "$TMP/gb" ]; then echo "FAIL: an output was written"; fail=1; fi
# No half-written outputs were left in the temp dir.
if ls "$TMP" | grep -q '\.tmp\.'; then echo "FAIL: temp files left"; fail=1; fi
exit $fail
