#!/usr/bin/env bash
# `safevln lidar waypoints` on the real Intel Lab log: a complete run writes every output, the
# command it records in summary.json runs again, and the rerun writes identical CSVs.
set -eu
BIN=$1
DATA=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
LOG="$DATA/lidar/carmen/intel-corrected.log.gz"
"$BIN" lidar waypoints "$LOG" --max-scans 60 --pictures 3,59 --json --no-progress \
  --out "$TMP/a" > "$TMP/a.json"
for f in waypoints.csv scans.csv summary.json map.png scan_3.png scan_59.png; do
  [ -s "$TMP/a/$f" ] || { echo "FAIL: missing $f"; exit 1; }
done
[ "$(grep -c . "$TMP/a/scans.csv")" -eq 61 ] || { echo "FAIL: scans.csv rows"; exit 1; }
cmd=$(sed -n 's/^ *"command": "\(.*\)",$/\1/p' "$TMP/a/summary.json")
case "$cmd" in "safevln lidar waypoints $LOG "*) ;; *) echo "FAIL: command '$cmd'"; exit 1 ;; esac
# Rerun the recorded command (the binary for "safevln", another --out).
rerun=$(echo "${cmd#safevln }" | sed 's| --out [^ ]*||')
eval "\"$BIN\" $rerun --out \"$TMP/b\"" > /dev/null
cmp "$TMP/a/waypoints.csv" "$TMP/b/waypoints.csv"
# Times differ between runs; every other column of scans.csv must not.
cut -d, -f1-10 "$TMP/a/scans.csv" > "$TMP/a.cut"
cut -d, -f1-10 "$TMP/b/scans.csv" > "$TMP/b.cut"
cmp "$TMP/a.cut" "$TMP/b.cut"
echo "ok: $cmd"
