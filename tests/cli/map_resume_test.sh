#!/usr/bin/env bash
# A small map run once straight through with one job, and once with two jobs killed (-9) part-way,
# given a cut-off last line, and resumed: the two maps must be identical but for the timing
# column, and no cell may be lost or duplicated. The grids 4, 8, 16, refined up to 32 where the
# fits disagree, give cells of two different finest N (the knots column).
set -euo pipefail
gaitopt=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
args=(map --speeds 0.4:1.3:5 --steps 0.3:1.2:4 --knots 4,8,16 --end-refinement 2 --max-knots 32 --starts 1 --curve-steps "" --no-figures)

"$gaitopt" "${args[@]}" --jobs 1 --out "$work/a" > /dev/null 2>&1

"$gaitopt" "${args[@]}" --jobs 2 --out "$work/b" > /dev/null 2>&1 &
pid=$!
lines=0
while [ "$lines" -lt 4 ] && kill -0 "$pid" 2>/dev/null; do
  sleep 0.01
  if [ -f "$work/b/cells.jsonl" ]; then lines=$(wc -l < "$work/b/cells.jsonl"); fi
done
kill -9 "$pid" 2>/dev/null || true
wait "$pid" 2>/dev/null || true
at_kill=$(wc -l < "$work/b/cells.jsonl")
if [ "$at_kill" -ge 21 ]; then
  echo "FAIL: the map finished (${at_kill} lines) before it could be killed"
  exit 1
fi
test ! -e "$work/b/map.csv" || { echo "FAIL: a killed map left map.csv"; exit 1; }
printf '{"chain": 0, "speed_in' >> "$work/b/cells.jsonl"   # a line cut short by the kill

"$gaitopt" "${args[@]}" --jobs 2 --out "$work/b" > /dev/null 2>&1

cells=$(tail -n +2 "$work/b/cells.jsonl" | wc -l)
unique=$(tail -n +2 "$work/b/cells.jsonl" | sed 's/"gait".*//' | sort -u | wc -l)
[ "$cells" -eq 20 ] || { echo "FAIL: ${cells} cell lines after the resume, expected 20"; exit 1; }
[ "$unique" -eq 20 ] || { echo "FAIL: duplicated cells after the resume"; exit 1; }
# Every column but seconds (the 18th) must agree.
if ! diff <(cut -d, -f1-17,19- "$work/a/map.csv") <(cut -d, -f1-17,19- "$work/b/map.csv"); then
  echo "FAIL: the resumed two-job map differs from the one-job map"
  exit 1
fi
# A DIR holding a map of other options is refused.
if "$gaitopt" map --speeds 0.4:1.3:6 --steps 0.3:1.2:4 --knots 8,16 --starts 1 --curve-steps "" --no-figures \
     --out "$work/b" 2> "$work/err.txt"; then
  echo "FAIL: a map of other options was resumed"
  exit 1
fi
grep -q "other options" "$work/err.txt" || { echo "FAIL: unclear error: $(cat "$work/err.txt")"; exit 1; }
refined=$(grep -c ",4 8 16 32," "$work/a/map.csv" || true)  # the knots column
[ "$refined" -gt 0 ] || { echo "FAIL: no cell was refined to N = 32"; exit 1; }
echo "map resume: ${refined} cells refined to N = 32; killed at ${at_kill} lines, resumed to 20 cells, identical to the one-job map"
