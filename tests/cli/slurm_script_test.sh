#!/usr/bin/env bash
# docs/slurm/map96.sbatch as Slurm would run it, on a small grid: an `srun` stand-in starts the ranks
# with mpirun -np 2, so the script's command line is checked against gaitopt's own options and
# its map is made on two ranks. Skipped (exit 77) where the build has no MPI or mpirun is missing.
set -euo pipefail
gaitopt=$1
work=$2
have_mpi=$3
script=$(dirname "$0")/../../docs/slurm/map96.sbatch
if [ "$have_mpi" != "ON" ]; then echo "SKIP: this build has no MPI"; exit 77; fi
command -v mpirun > /dev/null || { echo "SKIP: mpirun not found (Debian openmpi-bin)"; exit 77; }
export OMPI_ALLOW_RUN_AS_ROOT=1 OMPI_ALLOW_RUN_AS_ROOT_CONFIRM=1 OMPI_MCA_rmaps_base_oversubscribe=1
rm -rf "$work"
mkdir -p "$work/bin"
cat > "$work/bin/srun" << 'SRUN'
#!/usr/bin/env bash
[ "$1" = "--mpi=pmix" ] || { echo "srun stand-in: expected --mpi=pmix first, got $1" >&2; exit 1; }
shift
exec mpirun -np 2 "$@"
SRUN
chmod +x "$work/bin/srun"
cd "$work"
PATH="$work/bin:$PATH" GAITOPT="$gaitopt" GAITOPT_MAP_OUT="$work/map" GAITOPT_MAP_SPEEDS=0.4:0.8:3 \
  GAITOPT_MAP_STEPS=0.5,0.8 GAITOPT_MAP_PIECE=2 GAITOPT_MAP_FIGURES=--no-figures SLURM_CPUS_PER_TASK=1 \
  bash "$script" > job.log 2>&1 || { cat job.log; exit 1; }
python3 - "$work/map" << 'PY'
import csv, json, sys
d = sys.argv[1]
rows = list(csv.DictReader(open(d + "/map.csv")))
s = json.load(open(d + "/summary.json"))
p = s["provenance"]["options"]
assert len(rows) == 6, f"{len(rows)} cells, expected 6"
assert all(r["status"] == "converged" for r in rows), [r["status"] for r in rows]
assert sorted({r["rank"] for r in s["ranks"]}) == [0, 1], s["ranks"]
assert p["piece_length"] == 2, p
print("slurm script: 6 cells on 2 ranks, pieces of 2")
PY
