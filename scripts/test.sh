#!/usr/bin/env bash
# The test suite from a fresh machine: install, build, then every ctest test.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/build.sh
cd build
ctest --output-on-failure -j"$(nproc)"
