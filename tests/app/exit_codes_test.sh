#!/usr/bin/env bash
# Exit statuses that mean what they say (the CLI as a user runs it):
#   a failing environment is exit 1 with one line naming what failed, and leaves no output file:
#     ffmpeg missing, ffmpeg failing, a folder gone at write time;
#   run refuses a map folder of another sweep before its first stage (exit 2), naming the option
#   that differs, and leaves the folder as it was.
# Usage: exit_codes_test.sh GAITOPT GAIT_FILE WORK_DIR
set -uo pipefail
gaitopt=$1
gait=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() { echo "FAIL: $*"; exit 1; }
# One line on stderr, matching $2; exit status $1.
expect() {
  local status=$1 regex=$2 got=$3 err=$4
  [ "$got" -eq "$status" ] || fail "exit status $got, expected $status; stderr: $(cat "$err")"
  [ "$(wc -l < "$err")" -eq 1 ] || fail "expected one line on stderr, got: $(cat "$err")"
  grep -Eq "$regex" "$err" || fail "stderr does not match '$regex': $(cat "$err")"
}

# ffmpeg missing: the environment, before any work.
mkdir missing && cd missing
PATH=/nonexistent "$gaitopt" render "$gait" -o walk.mp4 2> err.txt; status=$?
expect 1 "^gaitopt: error: ffmpeg not found on PATH" $status err.txt
[ "$(ls)" = "err.txt" ] || fail "ffmpeg missing left files: $(ls)"
cd ..

# A failing ffmpeg (one that exits 1 at once): exit 1 naming ffmpeg, no video, no temporary file.
mkdir -p bin failing
printf '#!/bin/sh\nexit 1\n' > bin/ffmpeg
chmod +x bin/ffmpeg
cd failing
PATH="$work/bin:$PATH" "$gaitopt" render "$gait" -o walk.mp4 --still walk.png --steps 1 --width 64 --height 48 \
  2> err.txt; status=$?
expect 1 "^gaitopt: error: .*ffmpeg" $status err.txt
[ "$(ls -A)" = "err.txt" ] || fail "a failing ffmpeg left files: $(ls -A)"
cd ..

# A folder that was writable when the flags were checked and is gone when the report is written:
# simulate checks -o, then blocks opening the gait (a FIFO) until the folder has been removed.
mkdir gone && cd gone
mkdir out
mkfifo gait.fifo
"$gaitopt" simulate gait.fifo -o out/report.json > /dev/null 2> err.txt &
pid=$!
exec 3> gait.fifo  # returns once simulate opens the FIFO, after its checks
rm -rf out
cat "$gait" >&3
exec 3>&-
wait $pid; status=$?
expect 1 "^gaitopt: error: out/report.json: " $status err.txt
[ ! -e out ] || fail "the folder came back"
cd ..

# run refuses DIR/map holding another sweep's cells (--knots 6, not run's 8,16,32) at once.
mkdir refused && cd refused
"$gaitopt" map --speeds 0.5 --step-lengths 0.5 --curve-steps "" --knots 6 --no-figures --out r/map \
  > /dev/null 2>&1 || fail "the small map failed"
before=$(find r -type f -exec sha256sum {} + | sort)
"$gaitopt" run --out r --map-speeds 0.5 --map-steps 0.5 > out.txt 2> err.txt; status=$?
expect 2 "^gaitopt: error: r/map/cells.jsonl holds a sweep of other options .*--knots" $status err.txt
[ ! -s out.txt ] || fail "run started: $(cat out.txt)"
after=$(find r -type f -exec sha256sum {} + | sort)
[ "$before" = "$after" ] || fail "the refused run changed the folder"
cd ..

echo "exit codes: ffmpeg missing and failing, a folder gone at write time: 1; run refuses another sweep's map: 2"
