#!/usr/bin/env bash
# Install what is missing, build, run every test. The README's second command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${QUADGRASP_BUILD_DIR:-build}
bash scripts/configure.sh "$build"
cmake --build "$build" -j "${QUADGRASP_JOBS:-2}"
ctest --test-dir "$build" --output-on-failure -j "${QUADGRASP_JOBS:-2}" --timeout 600
