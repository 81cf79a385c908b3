#!/usr/bin/env bash
# Exit statuses that mean what they say (the CLI as a user runs it):
#   a failing environment is exit 1 with one line naming what failed, and leaves no output file:
#     ffmpeg missing, ffmpeg failing, a folder gone at write time.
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

echo "exit codes: ffmpeg missing and failing, a folder gone at write time: 1"
