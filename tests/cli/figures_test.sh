#!/usr/bin/env bash
# Every figure command (the ones scripts/figures runs for the docs) on a small input: each
# output is a real image of the expected size (PNG header, SVG root and legend, APNG frame
# count), --width is honoured, and a format that contradicts the file name is refused before
# anything is written.
set -u
BIN=$1
DATA=$2
REPO=$(cd "$(dirname "$0")/../.." && pwd)
PY=/usr/bin/python3  # Debian python3 (scripts/setup), standard library only
TMP=$(mktemp -d)
trap 'rm -rf "$TMP"' EXIT
cd "$TMP" || exit 1
fail=0
ok() { echo "ok: $*"; }
bad() { echo "FAIL: $*"; fail=1; }
runs() { "$@" >"$TMP/cmd.log" 2>&1 || { bad "$*"; cat "$TMP/cmd.log"; }; }

# "W H" of a PNG from its IHDR; "" when the file is not a PNG.
png_size() {
  [ "$(head -c 8 "$1" | od -An -tx1 | tr -d ' \n')" = "89504e470d0a1a0a" ] || return 0
  od -An -tu1 -j16 -N8 "$1" |
    awk '{ printf "%d %d\n", $1*16777216+$2*65536+$3*256+$4, $5*16777216+$6*65536+$7*256+$8 }'
}
expect_png() {  # file, "W H" or "" for any size
  local s
  s=$(png_size "$1")
  if [ -z "$s" ]; then bad "$1: not a PNG"; elif [ -n "$2" ] && [ "$s" != "$2" ]; then
    bad "$1: size $s, expected $2"
  else ok "$1: PNG $s"; fi
}
# acTL frame count = number of fcTL chunks (>= 2), every chunk's CRC right.
apng_frames() {
  "$PY" - "$1" <<'EOF'
import struct, sys, zlib
d = open(sys.argv[1], 'rb').read()
assert d[:8] == b'\x89PNG\r\n\x1a\n'
at, declared, fctl = 8, -1, 0
while at < len(d):
    n, = struct.unpack('>I', d[at:at + 4]); t = d[at + 4:at + 8]; body = d[at + 4:at + 8 + n]
    assert struct.unpack('>I', d[at + 8 + n:at + 12 + n])[0] == zlib.crc32(body), 'crc'
    if t == b'acTL': declared = struct.unpack('>I', body[4:8])[0]
    if t == b'fcTL': fctl += 1
    at += 12 + n
print(fctl if declared == fctl else -1)
EOF
}

"$BIN" gen benchmark --out data/benchmark --seed 3 --houses-train 1 --houses-val-unseen 1 \
  --houses-test 1 --paths-train 2 --paths-val-seen 1 --paths-unseen 2 --no-tiny --no-progress \
  >/dev/null 2>gen.err || { cat gen.err; exit 1; }
ID=$("$PY" -c "
import gzip, json
e = json.load(gzip.open('data/benchmark/val_unseen/val_unseen.json.gz'))['episodes']
print(min(x['episode_id'] for x in e))")

# Episode figure: PNG at the requested width, SVG with its legend, a contradicting format.
# --out is a directory; the file inside is named after the episode.
runs "$BIN" viz episode --agent oracle --episode-id "$ID" --width 640 --out fig
cp "fig/val_unseen_${ID}_oracle.png" ep.png || bad "viz episode: no fig/val_unseen_${ID}_oracle.png"
w=$(png_size ep.png | cut -d' ' -f1)
[ "$w" = 640 ] && ok "viz episode --width 640 gives a 640 px wide PNG" || bad "ep.png width $w"
runs "$BIN" viz episode --agent oracle --episode-id "$ID" --format svg --out fig
cp "fig/val_unseen_${ID}_oracle.svg" ep.svg || bad "viz episode: no fig/val_unseen_${ID}_oracle.svg"
if "$PY" -c "
import sys, xml.etree.ElementTree as E
r = E.parse('ep.svg').getroot()
assert r.tag == '{http://www.w3.org/2000/svg}svg', r.tag
text = ' '.join(t.text or '' for t in r.iter('{http://www.w3.org/2000/svg}text'))
for s in ['Episode $ID - oracle', 'start', 'goal', 'success radius (3 m)', 'reference path',
          'trajectory', 'colliding step', 're-selection', 'dynamic obstacle', 'end point']:
    assert s in text, s
"; then ok "viz episode SVG: well-formed, title and legend"; else bad "ep.svg"; fi
: >a_file
"$BIN" viz episode --agent oracle --episode-id "$ID" --out a_file >/dev/null 2>bad.err
[ $? -eq 2 ] && grep -q -- "--out: exists and is not a directory" bad.err &&
  ok "viz episode --out FILE refused (a directory is expected)" || bad "--out file: $(cat bad.err)"

# Bad figure flags: exit 2, one line naming the flag, nothing written.
for args in "viz episode --width 10 --out w" "viz episode --dpi 0 --out w" \
  "viz episode --format jpg --out w" "viz video --view-width 5 --out w" \
  "viz video --frame-ms 1 --out w" "viz heatmap --format gif --house 0 --out w"; do
  flag=$(echo "$args" | grep -o -- '--[a-z-]*' | head -1)
  # shellcheck disable=SC2086
  case $args in viz\ heatmap*) extra=() ;; *) extra=(--episode-id "$ID") ;; esac
  "$BIN" $args "${extra[@]}" >/dev/null 2>flag.err
  rc=$?
  if [ $rc -eq 2 ] && [ "$(wc -l <flag.err)" -eq 1 ] && grep -q -- "$flag" flag.err && [ ! -e w ]; then
    ok "$args: refused"
  else
    bad "$args: exit $rc, $(cat flag.err)"
  fi
done

# Episode video, and eval --video.
runs "$BIN" viz video --agent oracle --episode-id "$ID" --view-width 128 --out vid
cp "vid/val_unseen_${ID}_oracle.png" video.png || bad "viz video: no vid/val_unseen_${ID}_oracle.png"
n=$(apng_frames video.png)
[ "${n:-0}" -ge 2 ] && ok "viz video: APNG with $n frames" || bad "video.png frames: $n"
read -r vw vh <<<"$(png_size video.png)"
[ "${vw:-0}" -gt 128 ] && [ "${vh:-0}" -ge $((30 + 96)) ] && ok "video $vw x $vh: view beside map" ||
  bad "video.png size $vw x $vh"
runs "$BIN" eval --agent oracle --max-episodes 2 --video 1 --out run
v=$(ls run/videos/episode_*.png 2>/dev/null | head -1)
[ -n "$v" ] && [ "$(apng_frames "$v")" -ge 2 ] && ok "eval --video 1 wrote $v" || bad "eval --video"

# Heatmap (shipped waypoint model), delta sweep on one house, panorama, house, floor plan, LiDAR.
runs "$BIN" viz heatmap --waypoint-model "$REPO/models/waypoint/waypoint.ckpt" --out heat
cp heat/val_unseen_house0_viewpoint0.png heat.png || bad "viz heatmap: no heat/val_unseen_house0_viewpoint0.png"
expect_png heat.png "1290 444"
runs "$BIN" eval waypoint --predictor learned --waypoint-model "$REPO/models/waypoint/waypoint.ckpt" \
  --mask none --mask 2d@1.0 --sweep --max-houses 1 --max-viewpoints 2 --out sweep
expect_png sweep/delta_sweep.png "1440 440"
"$PY" -c "import xml.etree.ElementTree as E; E.parse('sweep/delta_sweep.svg')" &&
  grep -q '>1e-6<' sweep/delta_sweep.svg && grep -q '>1e-2<' sweep/delta_sweep.svg &&
  ok "sweep SVG labels 1e-6 ... 1e-2" || bad "sweep svg"
scene=$(ls data/benchmark/scenes/*/*.ply | head -1)
runs "$BIN" render panorama "$scene" --modalities depth,rgb,semantic --depth-res 64 --rgb-res 48 \
  --out pano
h_depth=$(png_size pano/panorama_depth.png | cut -d' ' -f2)
[ -n "$h_depth" ] && [ "$(png_size pano/panorama_rgb.png | cut -d' ' -f2)" = "$h_depth" ] &&
  [ "$(png_size pano/panorama_semantic.png | cut -d' ' -f2)" = "$h_depth" ] &&
  ok "panorama strips equally high ($h_depth px)" || bad "panorama heights"
expect_png pano/panorama_depth.png "$((12 * 96)) $((34 + 96 + 46))"
runs "$BIN" gen houses --count 1 --seed 1 --out houses --quiet
expect_png "$(ls houses/*/*_topdown.png | head -1)" ""
runs "$BIN" gen floorplan "$DATA/floorplans/simple_rooms.png" --resolution 0.05 --out fp
expect_png fp/topdown.png ""
runs "$BIN" lidar waypoints "$DATA/lidar/carmen/intel-corrected.log.gz" --max-scans 30 \
  --pictures 3 --no-progress --out lidar
expect_png lidar/map.png ""
expect_png lidar/scan_3.png ""
exit $fail
