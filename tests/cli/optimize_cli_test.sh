#!/usr/bin/env bash
# `gaitopt optimize` where a pattern on stdout is not enough: warnings on stderr and in the gait
# file, "the answer" in the gait file, a solver failure (exit 4) that prints no cost and writes no
# file, and gait files that do not depend on --jobs.
set -euo pipefail
gaitopt=$1
python=$2
work=$3
rm -rf "$work"
mkdir -p "$work"
cd "$work"
fail() {
  echo "FAIL: $*"
  exit 1
}
# The collisional walk at (0.5, 0.5), D V_I^2 / (8 - 2 D^2) (docs/collisional.md, W1-W3).
walk=0.019913159

# 1. Two grids: the linear C_inf, 6.7e-4 (relative) below the collisional walk, with the whole
#    extrapolation C(16) - C_inf as its error (docs/optimizing.md, "The answer and its error"), which
#    covers that: one warning, that the order is not observed, on stderr and in the gait file.
"$gaitopt" optimize --speed 0.5 --step 0.5 --knots 8,16 --starts 1 --refine 0 -o linear.json > linear.out 2> linear.err ||
  fail "the linear solve exited $?"
grep -Eq "^gaitopt: warning: only two grids converged \(N = 8, 16\): the order of convergence is not observed, so the answer is the linear C_inf with the whole extrapolation 0\.001[0-9] as its error; add a third grid to --knots$" linear.err ||
  fail "no two-grid warning on stderr: $(cat linear.err)"
grep -Eq "answer +C_inf \(linear\) 0\.0199[0-9]+ ± 1\.[0-9]e-03  \(-[4-9]\.[0-9]e-04 relative to the analytic optimum\)" linear.out ||
  fail "no answer line: $(cat linear.out)"
"$python" - "$walk" linear.json linear.err <<'PY' || fail "linear.json"
import json, sys
walk, path, err = float(sys.argv[1]), sys.argv[2], open(sys.argv[3]).read()
g = json.load(open(path))
a = g["answer"]
assert a["source"] == "C_inf (linear)" and a["cost"] == g["cost_extrapolated"], a
assert abs(a["estimated_error"] - (g["cost"] - g["cost_extrapolated"])) < 1e-15, a
assert abs(a["cost"] - walk) <= a["estimated_error"], a
o = a["optimal_collisional"]
assert o["gait"] == "walking" and abs(o["cost"] - walk) < 1e-9, o
assert abs(o["relative_error"] - (a["cost"] / o["cost"] - 1)) < 1e-12, o
assert len(g["warnings"]) == 1 and "gaitopt: warning: " + g["warnings"][0] + "\n" == err, (g["warnings"], err)
PY

# 2. Three grids: the quadratic C_inf, within 5e-4 of the walk (docs/optimizing.md, "Convergence"), with its
#    error estimate max(|quadratic - linear|, 5e-3 |C - quadratic|) (docs/optimizing.md, "The answer
#    and its error"), and nothing to warn about.
"$gaitopt" optimize --speed 0.5 --step 0.5 --knots 8,16,32 --starts 1 --refine 0 -o quadratic.json > quadratic.out 2> quadratic.err ||
  fail "the quadratic solve exited $?"
test ! -s quadratic.err || fail "unexpected stderr: $(cat quadratic.err)"
grep -Eq "answer +C_inf \(quadratic\) 0\.0199[0-9]+ ± [0-9.]+e-0[4-6]  \(" quadratic.out || fail "no answer line: $(cat quadratic.out)"
"$python" - "$walk" quadratic.json <<'PY' || fail "quadratic.json"
import json, sys
walk, g = float(sys.argv[1]), json.load(open(sys.argv[2]))
a = g["answer"]
assert a["source"] == "C_inf (quadratic)" and a["cost"] == g["cost_extrapolated_quadratic"], a
q, l = g["cost_extrapolated_quadratic"], g["cost_extrapolated"]
assert abs(a["estimated_error"] - max(abs(q - l), 5e-3 * abs(g["cost"] - q))) < 1e-15, a
assert abs(a["cost"] - walk) <= a["estimated_error"], a
assert abs(a["cost"] / walk - 1) < 5e-4, a
assert g["warnings"] == [], g["warnings"]
PY

# 3. A solver failure: two objective evaluations per solve end every solve at maxeval_reached,
#    exit 4, no cost, no answer, no gait file.
status=0
"$gaitopt" optimize --speed 0.5 --step 0.5 --knots 6 --starts 1 --max-evaluations 2 --solver slsqp -o failed.json > failed.out 2> failed.err ||
  status=$?
[ "$status" -eq 4 ] || fail "a failed solve exited $status, expected 4"
grep -Eq "status +failed" failed.out || fail "no failed status: $(cat failed.out)"
grep -Eq "cost C +none" failed.out || fail "no 'cost C none': $(cat failed.out)"
! grep -Eq "cost C +[0-9]|answer|C_inf" failed.out || fail "a failed solve printed a cost: $(cat failed.out)"
test ! -e failed.json || fail "a failed solve wrote its gait file"
grep -q "failed.json not written: the solve failed" failed.err || fail "stderr does not say why: $(cat failed.err)"

# 4. --jobs: the same gait file with one thread and with two, apart from timings and provenance.
for j in 1 2; do
  "$gaitopt" optimize --speed 0.7 --step 1.0 --knots 8,16 --starts 4 --refine 0 --jobs $j -q -o jobs$j.json 2> jobs$j.err ||
    fail "--jobs $j exited $?"
done
"$python" - jobs1.json jobs2.json <<'PY' || fail "--jobs 1 and --jobs 2 differ"
import json, sys
def strip(x):
    if isinstance(x, dict):
        return {k: strip(v) for k, v in x.items() if k not in ("seconds", "provenance")}
    if isinstance(x, list):
        return [strip(v) for v in x]
    return x
a, b = (strip(json.load(open(p))) for p in sys.argv[1:])
assert len(a["solves"]) >= 5, len(a["solves"])
assert a == b, [k for k in a if a[k] != b[k]]
PY
echo "optimize: warnings, answer, failure and --jobs checked"
