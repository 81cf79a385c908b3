#!/usr/bin/env bash
# python.examples: both examples as a user runs them, each drawing its PNG (a real image of the
# size it asks for), from an empty directory.
set -euo pipefail
python=$1
examples=$2
work=$3  # this test's own directory, emptied first
rm -rf "$work"
mkdir -p "$work"
cd "$work"
"$python" "$examples/walk.py" walk.png
"$python" "$examples/fig4a.py" fig4a.png
"$python" - <<'PY'
import matplotlib.image as image
for name, size in [("walk.png", (600, 720)), ("fig4a.png", (576, 768))]:
    pixels = image.imread(name)
    assert pixels.shape[:2] == size, (name, pixels.shape)
    assert pixels.std() > 0.05, f"{name} is blank"
print("examples: walk.png and fig4a.png drawn")
PY
