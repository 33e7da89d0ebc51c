#!/usr/bin/env bash
# Install what is missing, build, and start the service on its embedded defaults
# (127.0.0.1:8080, 2 workers). The README's first command. Extra arguments go to
# `quadgrasp serve` (see `build/bin/quadgrasp serve --help`).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh build  # what the build needs: no test tools (the browser)
build=${QUADGRASP_BUILD_DIR:-build}
bash scripts/configure.sh "$build" -DQUADGRASP_BUILD_TESTS=OFF -DQUADGRASP_BUILD_BENCHMARKS=OFF
cmake --build "$build" -j "${QUADGRASP_JOBS:-2}" --target quadgrasp quadgrasp-import
exec "$build/bin/quadgrasp" serve "$@"
