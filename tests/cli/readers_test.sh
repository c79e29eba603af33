#!/usr/bin/env bash
# Real-format readers through the CLI: CARMEN PARAM lines and exact timestamps, the lidar
# tool's default output directory and minimum score, MovingAI cut-off files and mismatch
# reports, floor plans drawn on a white outside.
set -u
BIN=$(realpath "$1")
DATA=$(realpath "$2")
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
mkdir "$TMP/cwd" && cd "$TMP/cwd" || exit 1  # default outputs land here
fail=0
check() {  # check <description> <test command...>
  local what=$1; shift
  if "$@"; then echo "ok: $what"; else echo "FAIL: $what"; fail=1; fi
}
expect_exit() {  # expect_exit <code> <needle> <command...>: one stderr line holding needle
  local code=$1 needle=$2; shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  if [ $rc -ne "$code" ] || [ "$(grep -c . "$TMP/err")" -ne 1 ] || ! grep -qF -- "$needle" "$TMP/err"; then
    echo "FAIL (rc=$rc, want $code and '$needle'): $*"; cat "$TMP/err"; fail=1
  else
    echo "ok: $(cat "$TMP/err")"
  fi
}

# CARMEN: a short-range scanner whose no-return value is 2.5 m declares it in PARAM. Its 2.5 m
# readings are free space; read without the PARAM line they are hits 2.5 m away in every
# direction, and the mask marks the cells behind them (a larger p_o).
ranges=""
for i in $(seq 0 180); do if [ "$i" -ge 80 ] && [ "$i" -le 100 ]; then ranges+=" 1.5"; else ranges+=" 2.5"; fi; done
{
  echo "PARAM robot_front_laser_max 2.5 nohost 0"
  for t in 1134567890.123456 1134567890.223456 1134567890.323456; do
    echo "FLASER 181$ranges 0 0 0 0 0 0 $t nohost $t"
  done
} > "$TMP/short.log"
grep -v '^PARAM' "$TMP/short.log" > "$TMP/noparam.log"
"$BIN" lidar waypoints "$TMP/short.log" --out "$TMP/p" --no-progress >/dev/null 2>&1
"$BIN" lidar waypoints "$TMP/noparam.log" --out "$TMP/q" --no-progress >/dev/null 2>&1
check "PARAM max range recorded" grep -q '"range_max_m": 2.5' "$TMP/p/summary.json"
check "PARAM source recorded" grep -q '"source": "log"' "$TMP/p/summary.json"
po_p=$(awk -F, 'NR==2 {print $8}' "$TMP/p/scans.csv")
po_q=$(awk -F, 'NR==2 {print $8}' "$TMP/q/scans.csv")
check "phantom 2.5 m hits occupy cells only without PARAM ($po_p < $po_q)" \
  awk -v a="$po_p" -v b="$po_q" 'BEGIN { exit !(a < b) }'
# Timestamps keep every digit: three scans 0.1 s apart stay three distinct times.
check "exact timestamps" test "$(cut -d, -f3 "$TMP/p/scans.csv" | tail -n +2 | tr '\n' ' ')" = \
  "1134567890.123456 1134567890.223456 1134567890.323456 "

# The default output directory never replaces an earlier run's.
"$BIN" lidar waypoints "$TMP/short.log" --no-progress >/dev/null 2>&1
"$BIN" lidar waypoints "$TMP/short.log" --no-progress >/dev/null 2>&1
check "first default run" test -s "$TMP/cwd/out/lidar_waypoints/summary.json"
check "second default run beside it" test -s "$TMP/cwd/out/lidar_waypoints-2/summary.json"
expect_exit 2 "--max-scans" "$BIN" lidar waypoints "$TMP/short.log" --max-scans -1 --out "$TMP/m"
expect_exit 2 "--pictures" "$BIN" lidar waypoints "$TMP/short.log" --pictures -1 --out "$TMP/m"
expect_exit 2 "--seed" "$BIN" gen floorplan "$DATA/floorplans/simple_rooms.png" --resolution 0.05 --seed -1
expect_exit 2 "--min-score" "$BIN" lidar waypoints "$TMP/short.log" --min-score 1.5 --out "$TMP/m"
printf 'x' > "$TMP/afile"
expect_exit 2 "afile" "$BIN" lidar waypoints "$TMP/short.log" --out "$TMP/afile/sub"
expect_exit 2 "robot_front_laser_max" sh -c "printf 'PARAM robot_front_laser_max -1 h 0\n' > '$TMP/neg.log'; '$BIN' lidar waypoints '$TMP/neg.log' --out '$TMP/m'"
check "nothing written for bad input" test ! -e "$TMP/m"

# MovingAI: a scenario file cut inside its last optimal length is bad input (exit 2), not a
# planner mismatch (exit 1); a real mismatch is exit 1 and the JSON names line, expected and
# computed lengths.
MAP="$DATA/movingai/maze-32-32-2.map"
SCEN="$DATA/movingai/maze-32-32-2-even-1.scen"
head -c -8 "$SCEN" > "$TMP/cut.scen"
last=$(grep -c '' "$TMP/cut.scen")
expect_exit 2 "cut.scen: line $last" "$BIN" grid solve "$MAP" "$TMP/cut.scen"
awk 'NR == 3 { $9 = sprintf("%.8f", $9 + 1) } { print }' OFS='\t' "$SCEN" > "$TMP/wrong.scen"
"$BIN" grid solve "$MAP" "$TMP/wrong.scen" --json > "$TMP/wrong.json" 2>/dev/null
rc=$?
check "a real mismatch exits 1 (got $rc)" test $rc -eq 1
check "the JSON lists the mismatch with both lengths" /usr/bin/python3 -c "
import json, sys
j = json.load(open('$TMP/wrong.json'))
m = j['mismatch_list']
assert j['mismatches'] == 1 and len(m) == 1 and m[0]['line'] == 3, m
assert abs(m[0]['expected_length'] - m[0]['computed_length'] - 1) < 1e-6, m
"
printf 'type octile\nheight 40000\nwidth 40000\nmap\n' > "$TMP/huge.map"
expect_exit 2 "huge.map" "$BIN" grid solve "$TMP/huge.map" "$SCEN"

# Floor plans: a black square room on white: the white outside gets no floor by default.
/usr/bin/python3 - "$TMP/room.pgm" <<'PY'
import sys
w = h = 60
px = bytearray([254]) * (w * h)
for i in range(20, 40):
    for (x, y) in ((i, 20), (i, 39), (20, i), (39, i)):
        px[y * w + x] = 0
open(sys.argv[1], "wb").write(b"P5\n%d %d\n255\n" % (w, h) + bytes(px))
PY
"$BIN" gen floorplan "$TMP/room.pgm" --resolution 0.1 > "$TMP/void.txt" 2>&1
"$BIN" gen floorplan "$TMP/room.pgm" --resolution 0.1 --outside free > "$TMP/free.txt" 2>&1
check "outside is void by default" grep -q "free 324, occupied 76, void 3200" "$TMP/void.txt"
check "--outside free keeps it" grep -q "free 3524, occupied 76, void 0" "$TMP/free.txt"
# A real ROS map whose corridors run off the map edge keeps its floor under the default.
"$BIN" gen floorplan "$DATA/floorplans/willow-full.pgm" --resolution 0.1 > "$TMP/willow.txt" 2>&1
check "willow keeps its floor" grep -q "outside * 0 free px" "$TMP/willow.txt"
exit $fail
