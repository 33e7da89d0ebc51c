#!/usr/bin/env bash
# Install what is missing, build, run every test. The README's second command.
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/install-deps.sh
build=${QUADGRASP_BUILD_DIR:-build}
bash scripts/configure.sh "$build"
cmake --build "$build" -j "${QUADGRASP_JOBS:-2}"
ctest --test-dir "$build" --output-on-failure -j "${QUADGRASP_JOBS:-2}" --timeout 600
# The concurrency tests under ThreadSanitizer (issue 15), in build-tsan, with cpp-httplib
# rebuilt instrumented from Debian's source (scripts/sanitize.sh; about 5 min on 2 cores).
# QUADGRASP_TSAN=0 skips it. ASan + UBSan over every test: scripts/sanitize.sh address.
if [ "${QUADGRASP_TSAN:-1}" != 0 ]; then
  bash scripts/sanitize.sh thread
fi
# Every fuzz target briefly (issue 15): QUADGRASP_FUZZ_SECONDS each (0: none), built with
# clang under ASan + UBSan in build-fuzz; a finding fails the run and is kept in
# tests/fuzz/regressions. The long runs: tests/fuzz/run.sh SECONDS (README).
seconds=${QUADGRASP_FUZZ_SECONDS:-20}
if [ "$seconds" != 0 ]; then
  QUADGRASP_FUZZ_SEED=${QUADGRASP_FUZZ_SEED:-1} bash tests/fuzz/run.sh "$seconds" || {
    status=$?
    [ $status -eq 77 ] || exit $status
  }
fi
