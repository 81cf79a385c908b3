#!/bin/bash
# The fine gait map of docs/gait-map.md ("On many processes"): 96 x 96 cells over the default
# ranges, chains cut into pieces of 2 speeds, on 256 MPI ranks of one solving thread each: 11 s
# of solving predicted, at 90 % efficiency (pieces of 2 cost 0.5 % of the labels; see the docs).
# Submit with `sbatch docs/slurm/map96.sbatch`; if the job is killed or reaches its time limit,
# submit it again: rank 0 resumes from $GAITOPT_MAP_OUT/cells.jsonl, with any number of ranks.
# Rank 0 alone writes, so the output directory must be on a file system it can reach; it also draws
# the figures, which need python3-matplotlib on its node (or set GAITOPT_MAP_FIGURES=--no-figures).
#SBATCH --job-name=gaitopt-map96
#SBATCH --ntasks=256
#SBATCH --cpus-per-task=1
#SBATCH --time=00:20:00
#SBATCH --output=gaitopt-map96-%j.log
set -euo pipefail

gaitopt=${GAITOPT:-gaitopt}                     # the gaitopt built with Open MPI (-DGAITOPT_MPI=ON)
out=${GAITOPT_MAP_OUT:-$PWD/gaitopt-map96}      # the map directory (resumed if it holds one)
speeds=${GAITOPT_MAP_SPEEDS:-0.1:2.0:96}        # V, from:to:count
steps=${GAITOPT_MAP_STEPS:-0.1:1.9:96}          # D, from:to:count
piece=${GAITOPT_MAP_PIECE:-2}                   # speeds per piece (0: whole chains; 8 up to 64 ranks)
figures=${GAITOPT_MAP_FIGURES:-}                # --no-figures to skip the PNGs

# srun starts the ranks through PMIx (Debian's Open MPI 4.1 is built with it); on a cluster whose
# Slurm lacks PMIx, `mpirun "$gaitopt" map ...` inside this allocation does the same.
srun --mpi=pmix "$gaitopt" map --speeds "$speeds" --step-lengths "$steps" --piece-length "$piece" \
  --jobs "${SLURM_CPUS_PER_TASK:-1}" --out "$out" $figures
