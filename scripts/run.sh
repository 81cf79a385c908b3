#!/usr/bin/env bash
# The main job from a fresh machine: install, build, then `gaitopt run` (arguments pass through).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
exec ./build/cli/gaitopt run "$@"
