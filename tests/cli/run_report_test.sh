#!/usr/bin/env bash
# `gaitopt run` on a tiny configuration: it must succeed, and every file its report links to must
# exist and be non-empty, and its tables hold the right numbers (check_values.py report).
set -euo pipefail
gaitopt=$1
dir=$2  # this test's own directory: the run's output in $dir/out, its log in $dir/run.log
rm -rf "$dir"
mkdir -p "$dir"
work=$dir/out
log=$dir/run.log
"$gaitopt" run --out "$work" --knots 6 --starts 1 --map-speeds 0.5,1.5 --map-steps 0.5,1.0 \
  --width 320 --height 240 --fps 10 --video-steps 1 > "$log" 2>&1 || { cat "$log"; exit 1; }
links=$(grep -o '](\([^)]*\))' "$work/report.md" | sed 's/^](//; s/)$//' | sort -u)
count=0
for link in $links; do
  [ -s "$work/$link" ] || { echo "FAIL: report links to $link, which is missing or empty"; exit 1; }
  count=$((count + 1))
done
[ "$count" -ge 22 ] || { echo "FAIL: only $count links in the report"; exit 1; }
for stage in 1 2 3 4 5 6; do
  grep -q "\[stage $stage/6" "$log" || { echo "FAIL: no progress line for stage $stage"; exit 1; }
done
# The walk's row: C at N = 6 (0.024231, as the multiple-shooting transcription finds it too, see
# cli.small_solve), which is also the answer with one grid, against the collisional walk 0.019913.
row="| walking (0.5, 0.5) | walking | converged | 0.024231 (N = 6) | 0.024231 (C (finest grid)) | 0.019913 (walking) | +2.2e-01 |"
grep -Fq "$row" "$work/report.md" || { echo "FAIL: no walking row '$row' in report.md"; grep walking "$work/report.md"; exit 1; }
# The walk uphill and downhill reaches the slope's lower bound max(0, sin G), where the collisional
# gaits tie (S19): the report says so instead of one gait's label.
for row in "| 0.099833 (the collisional gaits tie at the lower bound sin G) |" \
           "| 0.000000 (the collisional gaits tie at the lower bound max(0, sin G) = 0) |"; do
  grep -Fq "$row" "$work/report.md" || { echo "FAIL: no '$row' in report.md"; grep walking_ "$work/report.md"; exit 1; }
done
# The tendon gait's paragraph (docs/tendon.md): its label, the spring's share of the leg's work, the
# spring-mass gait at Srinivasan's point, MuJoCo's muscle cost. (At N = 6 no bounce is resolved: the
# zero-work gait itself is cli.tendon's.)
grep -Eq "^## The tendon gait" "$work/report.md" || { echo "FAIL: no tendon gait paragraph in report.md"; exit 1; }
grep -Eq "the spring does [0-9.]+ % of the leg's positive work .*a spring-mass gait of no muscle work exists here .*MuJoCo's muscle cost" \
  "$work/report.md" || { echo "FAIL: the tendon gait's paragraph"; grep -A2 "tendon gait" "$work/report.md"; exit 1; }
echo "run: $count linked files present"
# The numbers of the report's tables against the gait and replay files, MuJoCo and the analytic optimum.
"${3:-python3}" "$(dirname "$0")/check_values.py" report "$work"
