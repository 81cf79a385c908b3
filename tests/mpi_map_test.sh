#!/usr/bin/env bash
# gaitopt map under MPI (issue 14): the same map.csv (every column but seconds) and Fig. 4 points
# from `mpirun -np 2` and `-np 3` as from the threaded map; a job killed part way and resumed with
# another number of ranks loses and repeats no cell and gives the same map. Skipped (exit 77) where
# the build has no MPI or mpirun is missing.
set -euo pipefail
gaitopt=$1
work=$2
have_mpi=$3
if [ "$have_mpi" != "ON" ]; then echo "SKIP: this build has no MPI (-DGAITOPT_MPI=OFF or libopenmpi-dev missing)"; exit 77; fi
command -v mpirun > /dev/null || { echo "SKIP: mpirun not found (Debian openmpi-bin)"; exit 77; }
# As root Open MPI needs these; more ranks than cores need oversubscription.
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$work"
mkdir -p "$work"
cd "$work"
args=(--speeds 0.4:1.3:10 --steps 0.3:1.2:4 --knots 8,16 --starts 1 --curve-steps 0.5 --no-figures)
"$gaitopt" map "${args[@]}" --out a > a.log 2>&1 || { cat a.log; exit 1; }
same() {  # every column but seconds (the 18th), and Fig. 4's points
  diff <(cut -d, -f1-17,19- a/map.csv) <(cut -d, -f1-17,19- "$1/map.csv") &&
    diff a/fig4_points.csv "$1/fig4_points.csv"
}
for k in 2 3; do
  mpirun -np "$k" "$gaitopt" map "${args[@]}" --jobs 1 --out "np$k" > "np$k.log" 2>&1 || { cat "np$k.log"; exit 1; }
  same "np$k" || { echo "FAIL: mpirun -np $k gives another map"; exit 1; }
  ranks=$(python3 -c "import json,sys; print(len({r['rank'] for r in json.load(open('np$k/summary.json'))['ranks']}))")
  [ "$ranks" -eq "$k" ] || { echo "FAIL: summary.json's ranks name $ranks ranks, not $k"; exit 1; }
done
# Killed after a few cells (mpirun ends every rank), then resumed on two ranks.
mpirun -np 3 "$gaitopt" map "${args[@]}" --jobs 1 --out killed < /dev/null > killed.log 2>&1 &
job=$!
for _ in $(seq 600); do
  [ -f killed/cells.jsonl ] && [ "$(wc -l < killed/cells.jsonl)" -ge 7 ] && break
  sleep 0.05
done
kill -TERM "$job"
wait "$job" || true
at_kill=$(wc -l < killed/cells.jsonl)
[ "$at_kill" -lt 41 ] || { echo "FAIL: the map finished before the kill"; exit 1; }
test ! -e killed/map.csv || { echo "FAIL: a killed job left map.csv"; exit 1; }
mpirun -np 2 "$gaitopt" map "${args[@]}" --jobs 1 --out killed > resumed.log 2>&1 || { cat resumed.log; exit 1; }
cells=$(tail -n +2 killed/cells.jsonl | wc -l)
unique=$(tail -n +2 killed/cells.jsonl | python3 -c "import json,sys; print(len({(c['chain'], c['speed_index']) for c in map(json.loads, sys.stdin)}))")
[ "$cells" -eq 40 ] && [ "$unique" -eq 40 ] || { echo "FAIL: $cells cell lines ($unique distinct) after the resume, expected 40"; exit 1; }
same killed || { echo "FAIL: the resumed job gives another map"; exit 1; }
echo "mpi map: -np 2 and -np 3 identical to the threaded map; killed at $((at_kill - 1)) cells, resumed on 2 ranks to 40, identical"
