#!/usr/bin/env bash
# gaitopt map under MPI: the same map.csv (every column but seconds) and Fig. 4 points
# from `mpirun -np 2` and `-np 3` as from the threaded map, with whole chains and with pieces; a job
# whose scheduling rank, then a solving rank, is killed part way ends at once, and resumed with
# another number of ranks (and at last without MPI) loses and repeats no cell and gives the same
# map. Skipped (exit 77) where the build has no MPI or mpirun is missing.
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
# A mistake on the command line, or another subcommand than map, is one line from rank 0 and exit 2.
for bad in "map --bogus 1" "optimize --speed 0.5 --step 0.5"; do
  status=0
  # shellcheck disable=SC2086
  mpirun -np 2 "$gaitopt" $bad > bad.out 2> bad.err || status=$?
  lines=$(grep -c "^gaitopt: error" bad.err || true)
  [ "$status" -eq 2 ] && [ "$lines" -eq 1 ] || { echo "FAIL: mpirun -np 2 gaitopt $bad: exit $status, $lines error lines"; cat bad.err; exit 1; }
done
# The grids of --knots only: what is tested is how the ranks share a map, not its refinement.
args=(--speeds 0.4:1.3:10 --steps 0.3:1.2:4 --knots 8,16 --refine 0 --starts 1 --curve-steps 0.5 --no-figures)
"$gaitopt" map "${args[@]}" --out a > a.log 2>&1 || { cat a.log; exit 1; }
same() {  # every column but seconds (the 18th), Fig. 4's points and the analytic side shared by the ranks
  diff <(cut -d, -f1-17,19- a/map.csv) <(cut -d, -f1-17,19- "$1/map.csv") &&
    for f in fig4_points.csv fig4_curves.csv boundaries.csv; do diff a/$f "$1/$f" || return 1; done
}
for k in 2 3; do
  mpirun -np "$k" "$gaitopt" map "${args[@]}" --jobs 1 --out "np$k" > "np$k.log" 2>&1 || { cat "np$k.log"; exit 1; }
  same "np$k" || { echo "FAIL: mpirun -np $k gives another map"; exit 1; }
  ranks=$(python3 -c "import json,sys; print(len({r['rank'] for r in json.load(open('np$k/summary.json'))['ranks']}))")
  [ "$ranks" -eq "$k" ] || { echo "FAIL: summary.json's ranks name $ranks ranks, not $k"; exit 1; }
done
# Cut into pieces of 3 speeds: the map depends on the piece length only, not on the ranks.
"$gaitopt" map "${args[@]}" --piece-length 3 --out p > p.log 2>&1 || { cat p.log; exit 1; }
mpirun -np 3 "$gaitopt" map "${args[@]}" --piece-length 3 --jobs 1 --out np3p > np3p.log 2>&1 || { cat np3p.log; exit 1; }
diff <(cut -d, -f1-17,19- p/map.csv) <(cut -d, -f1-17,19- np3p/map.csv) ||
  { echo "FAIL: mpirun -np 3 --piece-length 3 gives another map than the threaded one"; exit 1; }

# Any rank killed part way ends the whole job (no rank is left waiting), and the job resumes with
# another K. Slower cells (three grids, two starts) so that the kill lands inside the map.
slow=(--speeds 0.4:1.3:10 --steps 0.3:1.2:4 --knots 8,16,32 --max-knots 64 --starts 2 --curve-steps 0.5 --no-figures)
"$gaitopt" map "${slow[@]}" --out b > b.log 2>&1 || { cat b.log; exit 1; }
rank_pid() {  # the pid of rank $2 among mpirun $1's children, from /proc (no procps on a minimal system)
  local d ppid
  for d in /proc/[0-9]*; do
    read -r _ _ _ ppid _ < "$d/stat" 2> /dev/null || continue
    [ "$ppid" = "$1" ] || continue
    tr '\0' '\n' < "$d/environ" 2> /dev/null | grep -qx "OMPI_COMM_WORLD_RANK=$2" && echo "${d#/proc/}"
  done
  return 0
}
lines() { if [ -f killed/cells.jsonl ]; then wc -l < killed/cells.jsonl; else echo 0; fi; }
kill_rank() {  # kill_rank K RANK LINES: mpirun -np K, rank RANK killed once the file has LINES lines
  mpirun -np "$1" "$gaitopt" map "${slow[@]}" --jobs 1 --out killed < /dev/null > "killed$1.log" 2>&1 &
  local job=$! pid=""
  for _ in $(seq 1200); do
    [ "$(lines)" -ge "$3" ] && pid=$(rank_pid "$job" "$2") && [ -n "$pid" ] && break
    sleep 0.05
  done
  [ -n "$pid" ] || { echo "FAIL: rank $2 of mpirun -np $1 not found"; kill "$job"; exit 1; }
  kill -KILL "$pid"
  for _ in $(seq 600); do kill -0 "$job" 2> /dev/null || break; sleep 0.1; done
  if kill -0 "$job" 2> /dev/null; then echo "FAIL: mpirun -np $1 hangs 60 s after rank $2 was killed"; kill -KILL "$job"; exit 1; fi
  if wait "$job"; then echo "FAIL: mpirun -np $1 exited 0 after rank $2 was killed"; exit 1; fi
  [ "$(lines)" -lt 41 ] || { echo "FAIL: the map finished before rank $2 was killed"; exit 1; }
  test ! -e killed/map.csv || { echo "FAIL: a killed job left map.csv"; exit 1; }
}
kill_rank 3 0 4  # the scheduling rank, which writes the cells
first=$(($(lines) - 1))
kill_rank 2 1 $((first + 5))  # a solving rank, on a resumed job
second=$(($(lines) - 1))
[ "$second" -gt "$first" ] || { echo "FAIL: the job resumed on 2 ranks added no cell"; exit 1; }
"$gaitopt" map "${slow[@]}" --out killed > resumed.log 2>&1 || { cat resumed.log; exit 1; }
cells=$(tail -n +2 killed/cells.jsonl | wc -l)
unique=$(tail -n +2 killed/cells.jsonl | python3 -c "import json,sys; print(len({(c['chain'], c['speed_index']) for c in map(json.loads, sys.stdin)}))")
[ "$cells" -eq 40 ] && [ "$unique" -eq 40 ] || { echo "FAIL: $cells cell lines ($unique distinct) after the resumes, expected 40"; exit 1; }
diff <(cut -d, -f1-17,19- b/map.csv) <(cut -d, -f1-17,19- killed/map.csv) && diff b/fig4_points.csv killed/fig4_points.csv ||
  { echo "FAIL: the killed and resumed job gives another map"; exit 1; }
echo "mpi map: -np 2 and -np 3 identical to the threaded map, and with pieces of 3; rank 0 of -np 3 killed at $first cells, rank 1 of -np 2 at $second, resumed without MPI to 40, identical"
