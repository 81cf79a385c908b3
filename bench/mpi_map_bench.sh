#!/usr/bin/env bash
# The default map (24 x 24) as `gaitopt map --jobs 2` (two threads in one process) and as
# `mpirun -np 2 gaitopt map --jobs 1` (two ranks of one thread), alternately, each into a fresh
# directory: the wall-clock ratio threads / MPI says what MPI costs on one machine (issue 14: at
# least 0.9). Usage: bench/mpi_map_bench.sh [GAITOPT] [REPEATS] [extra map options...]
set -euo pipefail
gaitopt=${1:-build/cli/gaitopt}
repeats=${2:-1}
shift $(($# < 2 ? $# : 2))
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT
seconds() { local t0=$EPOCHREALTIME; "$@" > /dev/null 2>&1; awk -v a="$t0" -v b="$EPOCHREALTIME" 'BEGIN { print b - a }'; }
for r in $(seq "$repeats"); do
  threads=$(seconds "$gaitopt" map --jobs 2 --no-figures --out "$work/threads$r" "$@")
  ranks=$(seconds mpirun -np 2 "$gaitopt" map --jobs 1 --no-figures --out "$work/ranks$r" "$@")
  diff <(cut -d, -f1-17,19- "$work/threads$r/map.csv") <(cut -d, -f1-17,19- "$work/ranks$r/map.csv") > /dev/null ||
    { echo "the two maps differ"; exit 1; }
  awk -v r="$r" -v t="$threads" -v m="$ranks" \
    'BEGIN { printf "run %d: --jobs 2 %.1f s, mpirun -np 2 --jobs 1 %.1f s, ratio %.3f\n", r, t, m, t / m }'
done
