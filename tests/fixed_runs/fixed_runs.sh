#!/usr/bin/env bash
# The fixed set of runs that proves a change moved code without changing a result: optimize at five
# points on both solvers and both grids, simulate, collisional (level and slope), boundaries, a
# small map with Fig. 4's curves and pieces, and slopes. Every output, less its provenance and
# timings (normalize.py), is hashed into DIR/manifest.sha256, to compare with expected.sha256.
# Usage: fixed_runs.sh GAITOPT DIR [SOLVERS]   (SOLVERS: "slsqp ipopt", the default, or "slsqp")
set -euo pipefail
gaitopt=$1
out=$2
solvers=${3:-slsqp ipopt}
here=$(cd "$(dirname "$0")" && pwd)
python=${GAITOPT_PYTHON:-/usr/bin/python3}
rm -rf "$out"
mkdir -p "$out"
# IPOPT's results depend, at the rounding level, on the BLAS under MUMPS; the record is of Debian's
# reference BLAS (libblas3, which scripts/install-deps.sh installs). Under another BLAS (OpenBLAS,
# say) the IPOPT runs are left out, and blas.err says so.
if [[ " $solvers " == *" ipopt "* ]]; then
  blas=$(ldd "$gaitopt" | awk '/libblas\.so/ {print $3}')
  if [ -n "$blas" ] && [[ "$(readlink -f "$blas")" != */blas/libblas.so.* ]]; then
    echo "fixed_runs: the IPOPT runs are left out: the BLAS in use is $(readlink -f "$blas"), the record's is the reference BLAS" >"$out/blas.err"
    solvers=slsqp
  fi
fi
cd "$out"

# optimize: walking, pendular running, impulsive running, the slow corner, a walk uphill with
# Margaria's weights; each on the even (m = 0) and end-refined (m = 2) grid, by each solver.
points=("0.5 0.5 0" "0.7 1.0 0" "1.5 0.5 0" "0.3 1.2 0" "0.5 0.5 0.1")
for solver in $solvers; do
  for m in 0 2; do
    for p in "${points[@]}"; do
      read -r v d g <<<"$p"
      name="optimize_${solver}_m${m}_V${v}_D${d}_G${g}"
      weights=1,0
      [ "$g" = 0 ] || weights=4,0.833333
      "$gaitopt" optimize --speed "$v" --step "$d" --slope "$g" --work-weights "$weights" \
        --end-refinement "$m" --solver "$solver" --jobs 2 -o "$name.json" >"$name.txt" || echo "exit $?" >>"$name.txt"
    done
  done
done

# An impossible force bound: each solver's infeasible outcome and exit status 3.
for solver in $solvers; do
  "$gaitopt" optimize --speed 0.5 --step 0.5 --knots 8 --starts 2 --force-max 0.5 --solver "$solver" --jobs 2 \
    >"infeasible_$solver.txt" || echo "exit $?" >>"infeasible_$solver.txt"
done

"$gaitopt" simulate optimize_slsqp_m2_V0.7_D1.0_G0.json --steps 2 -o simulate.json >simulate.txt
"$gaitopt" simulate optimize_slsqp_m2_V0.5_D0.5_G0.1.json -o simulate_slope.json >simulate_slope.txt
"$gaitopt" collisional --speed 0.8 --step 1.3 >collisional.txt
"$gaitopt" collisional --speed 0.5 --step 0.5 --slope -0.1 >collisional_slope.txt
"$gaitopt" boundaries --step-lengths 0.2,0.5,0.95,1.4 -o boundaries.csv >boundaries.txt
"$gaitopt" boundaries --step-lengths 0.5,1.0 --slope 0.1 -o boundaries_slope.csv >boundaries_slope.txt
# The map and slopes at the paper's method and the settings they had when the record was taken
# (their defaults since are optimize's).
old=(--solver slsqp --refine 2.5e-4 --max-knots 64)
"$gaitopt" map --speeds 0.3:1.5:5 --step-lengths 0.4:1.4:3 --curve-steps 0.8 --piece-length 2 \
  "${old[@]}" --force-max 1000 --jobs 2 --no-figures --out map >map.txt 2>map.err
"$gaitopt" slopes --speed 0.5 --step 0.6 --slopes -0.1:0.1:3 "${old[@]}" --jobs 2 --no-figures \
  --out slopes >slopes.txt

"$python" "$here/normalize.py" . >manifest.sha256
