#!/usr/bin/env bash
# `gaitopt render` as ffprobe reads its files back: the impulsive run's default video lasts at
# least 4 s (its frames as counted match the printed count), the still has the size asked for, and
# output names that a shell or ffmpeg would read as code or options are plain files.
set -euo pipefail
gaitopt=$1
walk=$2
impulsive=$3
work=$4
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
probe() { ffprobe -v error -count_frames -select_streams v:0 -show_entries "$1" -of csv=p=0 "file:$2"; }

out=$("$gaitopt" render "$impulsive" -o imp.mp4 --width 160 --height 120 --fps 10 2>/dev/null)
frames=$(echo "$out" | sed -n 's/^imp.mp4: \([0-9]*\) frames.*/\1/p')
[ -n "$frames" ] || fail "no frame count in: $out"
[ "$(probe stream=nb_read_frames imp.mp4)" = "$frames" ] || fail "ffprobe counts $(probe stream=nb_read_frames imp.mp4) frames, gaitopt said $frames"
duration=$(ffprobe -v error -show_entries format=duration -of csv=p=0 imp.mp4)
awk -v d="$duration" 'BEGIN { exit !(d >= 4.0) }' || fail "the impulsive run's default video lasts $duration s < 4 s"

"$gaitopt" render "$walk" -o w.mp4 --still w.png --steps 1 --fps 2 --width 320 --height 240 >/dev/null 2>&1
[ "$(probe stream=codec_name,width,height w.png)" = "png,320,240" ] || fail "still is $(probe stream=width,height w.png), not 320x240"

name='x $(touch pwned); y.mp4'
"$gaitopt" render "$walk" -o "$name" --steps 1 --fps 2 --width 64 --height 48 >/dev/null 2>&1
[ -s "$name" ] || fail "no file named '$name'"
[ ! -e pwned ] || fail "the output name ran as shell code"
"$gaitopt" render "$walk" -o -report.mp4 --steps 1 --fps 2 --width 64 --height 48 >/dev/null 2>&1
[ "$(probe stream=width,height -report.mp4)" = "64,48" ] || fail "-report.mp4 is not a 64x48 video"
# The overlay's cost is "the answer": C_inf (quadratic) of a three-grid gait, C of a one-grid gait,
# as the gait file stores them.
"$gaitopt" optimize --speed 0.5 --step 0.5 --knots 4,8,16 --starts 1 -q -o grids.json
for gait in grids.json "$walk"; do
  out=$("$gaitopt" render "$gait" -o g.mp4 --steps 1 --fps 1 --width 64 --height 48 2>/dev/null)
  expected=$(python3 -c "import json, sys; g = json.load(open(sys.argv[1])); q = g.get('cost_extrapolated_quadratic')
print('C_inf (quadratic) %.6f' % q if q is not None else 'C (finest grid) %.6f' % g['cost'])" "$gait")
  case "$out" in *"overlay $expected"*) ;; *) fail "overlay of $gait: expected '$expected' in: $out" ;; esac
done
rm -f grids.json g.mp4
left=$(ls -A | grep -c tmp || true)
[ "$left" = 0 ] || fail "temporary files left behind: $(ls -A)"
echo "render files: impulsive $frames frames, $duration s; still 320x240; odd names are files"
