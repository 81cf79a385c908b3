#!/usr/bin/env bash
# `cmake --install` into a fresh prefix: the installed gaitopt runs from P/bin with no source tree in
# sight of its data lookups, reports its version, and replays a gait with the model under
# P/share/gaitopt (not the source tree's copy). Where the build has the Python package, the
# installed package does the same from P/lib/python3.X/dist-packages.
set -euo pipefail
build=$1
work=$2
rm -rf "$work"
mkdir -p "$work"
cmake --install "$build" --prefix "$work/prefix" > "$work/install.log"
gaitopt="$work/prefix/bin/gaitopt"
version=$("$gaitopt" --version)
[[ "$version" =~ ^gaitopt\ [0-9]+\.[0-9]+\.[0-9]+\ \(git\ [0-9a-f]{7,}|^gaitopt\ [0-9]+\.[0-9]+\.[0-9]+\ \(git\ unknown ]] ||
  { echo "FAIL: --version printed '$version'"; exit 1; }
for f in models/point_mass_leg.xml scripts/figures.py scripts/fig2_profiles.py; do
  [ -s "$work/prefix/share/gaitopt/$f" ] || { echo "FAIL: $f not installed"; exit 1; }
done
cd "$work"
PATH="$work/prefix/bin:$PATH" gaitopt optimize --speed 0.5 --step 0.5 --knots 6 --starts 1 --refine 0 -q -o gait.json
PATH="$work/prefix/bin:$PATH" gaitopt simulate gait.json -o replay.json > simulate.log
model=$(/usr/bin/python3 -c 'import json,sys; print(json.load(open("replay.json"))["provenance"]["options"]["model"])')
[ "$model" = "$work/prefix/share/gaitopt/models/point_mass_leg.xml" ] ||
  { echo "FAIL: the installed gaitopt replayed with '$model'"; exit 1; }
echo "install: $version; model $model"
package=$(ls -d "$work"/prefix/lib/python3*/dist-packages 2>/dev/null || true)
if grep -q "_gaitopt" "$work/install.log"; then
  [ -n "$package" ] || { echo "FAIL: the Python package is not under lib/python3.X/dist-packages"; exit 1; }
  PYTHONPATH="$package" /usr/bin/python3 - "$work" <<'PY'
import sys
import gaitopt

work = sys.argv[1]
assert gaitopt.__file__.startswith(work + "/prefix/lib/"), gaitopt.__file__
replay = gaitopt.simulate(gaitopt.load("gait.json"))
model = replay.provenance["options"]["model"]
assert model == work + "/prefix/share/gaitopt/models/point_mass_leg.xml", model
print(f"install: the package at {gaitopt.__file__}; model {model}")
PY
fi
