#!/usr/bin/env bash
# Flags, poses and exit codes through the real CLI: every bad value must fail before any work
# with exit code 2 (1 only when a check ran and found problems), exactly one printable line on
# stderr naming the flag, and no output left behind; default outputs never replace old ones.
set -u
BIN=$(cd "$(dirname "$1")" && pwd)/$(basename "$1")  # absolute: some cases run elsewhere
DATA=$2
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
fail=0
ROOM="$DATA/scenes/simple_room.glb"

# expect_code <exit code> <needle-in-message> <command...>
expect_code() {
  local want=$1 needle=$2; shift 2
  "$@" >"$TMP/out" 2>"$TMP/err"
  local rc=$?
  local lines
  lines=$(grep -c . "$TMP/err")
  if [ $rc -ne "$want" ] || [ "$lines" -ne 1 ] || ! grep -qF -- "$needle" "$TMP/err"; then
    echo "FAIL (rc=$rc want $want, $lines stderr lines, want '$needle'): $*"; cat "$TMP/err"
    fail=1
  elif LC_ALL=C grep -q '[^ -~]' "$TMP/err"; then
    echo "FAIL (non-printable bytes in the message): $*"; fail=1
  else
    echo "ok ($rc): $(cat "$TMP/err")"
  fi
}
expect_error() { expect_code 2 "$@"; }
expect_no_file() {
  if [ -e "$1" ]; then echo "FAIL: $1 was written"; fail=1; fi
}

# 1. Non-finite poses are refused before Embree sees them (it aborts on NaN rays).
expect_error "--position" "$BIN" render panorama "$ROOM" --position nan nan nan --out "$TMP/r/p"
expect_error "--position" "$BIN" render panorama "$ROOM" --position 0 inf 0 --out "$TMP/r/p"
expect_error "--yaw-deg" "$BIN" render panorama "$ROOM" --yaw-deg nan --out "$TMP/r/p"
expect_error "--yaw-deg" "$BIN" render panorama "$ROOM" --yaw-deg -inf --out "$TMP/r/p"
# Counts of the benchmarks: 0 segfaulted (panoramas) or printed inf (queries).
expect_error "--panoramas: expected an integer in [1, " "$BIN" bench sim --panoramas 0
expect_error "--panoramas" "$BIN" bench sim --panoramas -3
expect_error "--queries" "$BIN" bench sim --queries 0
expect_error "--threads" "$BIN" bench sim --threads 0
expect_error "--seed: expected an integer >= 0, got '-1'" "$BIN" bench sim --seed -1
expect_error "--poses" "$BIN" bench safety --poses 0
expect_error "--plans" "$BIN" bench safety --plans -1

# 2. Poses that would render black images: outside the scene, or no floor under the camera.
expect_error "outside the scene's bounds" "$BIN" render panorama "$ROOM" --position 100 0 100 --out "$TMP/r/p"
printf 'v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 3\n' > "$TMP/wall.obj"
expect_error "no floor under the camera" "$BIN" render panorama "$TMP/wall.obj" --out "$TMP/r/p"
expect_error "--views" "$BIN" render panorama "$ROOM" --views 0 --out "$TMP/r/p"
expect_error "--depth-res" "$BIN" render panorama "$ROOM" --depth-res 100000 --out "$TMP/r/p"
mkdir -p "$TMP/taken/panorama_depth.png"
expect_error "is a directory" "$BIN" render panorama "$ROOM" --out "$TMP/taken"
printf 'x' > "$TMP/afile"
expect_error "exists and is not a directory (expected an output directory)" "$BIN" render panorama "$ROOM" --out "$TMP/afile"
expect_no_file "$TMP/r"
# Out-of-range values of the episode commands (fail before anything is loaded).
expect_error "--max-episodes: expected an integer >= 1, got '-5'" "$BIN" eval --max-episodes -5 --data-dir "$TMP"
expect_error "--max-episodes" "$BIN" eval --max-episodes 0 --data-dir "$TMP"
expect_error "--max-episodes" "$BIN" eval --max-episodes 010 --data-dir "$TMP"  # not octal 8
expect_error "--dynamic: expected a number in [0, 1], got '-0.5'" "$BIN" eval --agent etpnav --dynamic -0.5 --data-dir "$TMP"
expect_error "--dynamic" "$BIN" eval --agent etpnav --dynamic nan --data-dir "$TMP"
expect_error "--seed" "$BIN" eval --seed -1 --data-dir "$TMP"
expect_error "--threads" "$BIN" eval --threads 0 --data-dir "$TMP"
expect_error "--mask: bad LiDAR height" "$BIN" eval --agent etpnav --mask 2d@0 --data-dir "$TMP"
expect_error "--delta" "$BIN" eval --agent etpnav --delta inf --data-dir "$TMP"
expect_error "--detour-beyond" "$BIN" eval --agent etpnav --detour-beyond 0.2 --data-dir "$TMP"
expect_error "--preset: unknown preset 'paper2' (expected paper, released or cspace)" "$BIN" eval --agent etpnav --preset paper2 --data-dir "$TMP"
expect_error "--preset" "$BIN" demo --preset x --data-dir "$TMP/nobench"
expect_error "--preset" "$BIN" experiments jps --preset x --data-dir "$TMP/nobench" --out "$TMP/ex"
expect_error "--tryout: unknown value 'on'" "$BIN" eval --agent etpnav --tryout on --data-dir "$TMP"
expect_error "--reselect-after: unknown value" "$BIN" eval --agent etpnav --reselect-after x --data-dir "$TMP"
# The released trigger needs a Tryout that can run with sliding on, and is ETPNav's.
expect_error "--reselect-after: trapped needs Tryout on, but --tryout auto is off with sliding" "$BIN" eval --agent etpnav --safe-vln full --reselect-after trapped --data-dir "$TMP"
expect_error "--reselect-after: trapped needs the straight controller" "$BIN" eval --agent etpnav --safe-vln full --reselect-after trapped --tryout motion --controller jps --data-dir "$TMP"
expect_error "--reselect-after: etpnav only" "$BIN" eval --agent cwp --safe-vln full --reselect-after trapped --tryout motion --data-dir "$TMP"
expect_no_file "$TMP/ex"
expect_error "--max-episodes" "$BIN" viz episode --episode-id 1 --max-episodes -2 --data-dir "$TMP"
expect_error "--episode-id" "$BIN" viz episode --episode-id -1 --data-dir "$TMP"
: >"$TMP/a_file"
expect_error "exists and is not a directory" "$BIN" viz episode --episode-id 1 --data-dir "$TMP" --out "$TMP/a_file"
expect_error "--max-episodes: expected an integer >= 1 or -1" "$BIN" demo --max-episodes 0 --data-dir "$TMP/nobench"
expect_error "--dynamic" "$BIN" demo --dynamic 2 --data-dir "$TMP/nobench"
expect_error "--seed" "$BIN" demo --seed -1 --data-dir "$TMP/nobench"
expect_no_file "$TMP/nobench"
expect_error "--paths-tiny" "$BIN" gen benchmark --paths-tiny 0 --out "$TMP/gb"
expect_error "--houses-train" "$BIN" gen benchmark --houses-train -2 --out "$TMP/gb"
expect_no_file "$TMP/gb"
expect_error "--count" "$BIN" gen houses --count 0 --out "$TMP/gh"
expect_error "--min-geodesic" "$BIN" gen episodes "$ROOM" --min-geodesic nan --out "$TMP/ge"
expect_error "--max-problems" "$BIN" data check "$DATA/r2r-ce/val_unseen.json.gz" --max-problems -1
expect_no_file "$TMP/gh"
expect_no_file "$TMP/ge"

# 3. Usage errors exit 2 with one line naming the flag; --help and --version exit 0.
expect_error "safevln render panorama: The following argument was not expected: --bogus" "$BIN" render panorama "$ROOM" --bogus
expect_error "scene is required" "$BIN" render panorama
expect_error "extra" "$BIN" render panorama "$ROOM" extra
expect_error "--position" "$BIN" render panorama "$ROOM" --position 1 2
expect_error "--views" "$BIN" render panorama "$ROOM" --views abc
expect_error "A subcommand is required" "$BIN"
for args in "--help" "render panorama --help" "eval --help"; do
  # shellcheck disable=SC2086
  if ! "$BIN" $args >"$TMP/out" 2>"$TMP/err" || ! grep -q "Usage" "$TMP/out" || [ -s "$TMP/err" ]; then
    echo "FAIL: safevln $args did not print its help with exit code 0"; fail=1
  fi
done
if [ "$("$BIN" --version)" != "safevln 0.1.0" ]; then echo "FAIL: --version"; fail=1; fi
# Exit code 1 is kept for "a check ran and found problems": one re-worded instruction makes
# `data check` report a token mismatch.
gunzip -c "$DATA/r2r-ce/val_unseen.json.gz" |
  sed -E '0,/"instruction_text": "/s//"instruction_text": "zebra /' > "$TMP/mismatch.json"
"$BIN" data check "$TMP/mismatch.json" >"$TMP/out" 2>"$TMP/err"
rc=$?
if [ $rc -ne 1 ] || ! grep -q " [1-9][0-9]* token mismatch" "$TMP/out"; then
  echo "FAIL (rc=$rc, want 1 and a token mismatch): data check"; head -3 "$TMP/out"; fail=1
else
  echo "ok (1): $(head -1 "$TMP/out")"
fi

# 4. Bytes read from a binary file are escaped in the message.
printf 'ply\nformat ascii 1.0\n\x1b[31m\xff\xfe key\nend_header\n' > "$TMP/binary.ply"
expect_error "unknown header keyword '\\x1B[31m\\xFF\\xFE'" "$BIN" scene info "$TMP/binary.ply"
printf 'type \x1b[31m\xff\xfe\nheight 2\nwidth 2\nmap\n..\n..\n' > "$TMP/binary.map"
printf 'version 1\n' > "$TMP/binary.scen"
expect_error '\x1B[31m\xFF\xFE' "$BIN" grid solve "$TMP/binary.map" "$TMP/binary.scen"

# Default outputs go under out/<command>/ and never replace an earlier run's files.
mkdir -p "$TMP/cwd"
(cd "$TMP/cwd" && "$BIN" render panorama "$ROOM" --modalities depth >"$TMP/run1" 2>&1 &&
  "$BIN" render panorama "$ROOM" --modalities depth >"$TMP/run2" 2>&1)
if ! grep -q "wrote out/render/simple_room/panorama_depth.png" "$TMP/run1" ||
   ! grep -q "wrote out/render/simple_room-2/panorama_depth.png" "$TMP/run2" ||
   [ ! -s "$TMP/cwd/out/render/simple_room/panorama_depth.png" ] ||
   [ ! -s "$TMP/cwd/out/render/simple_room-2/panorama_depth.png" ]; then
  echo "FAIL: default render outputs"; cat "$TMP/run1" "$TMP/run2"; fail=1
else
  echo "ok: two default renders in out/render/simple_room and out/render/simple_room-2"
fi
if ls "$TMP/cwd" | grep -qv '^out$'; then echo "FAIL: files in the working directory"; fail=1; fi
if find "$TMP" -name '*.tmp.*' | grep -q .; then echo "FAIL: temp files left"; fail=1; fi
exit $fail
