#!/usr/bin/env bash
# The test suite under sanitizers (issue 15), each in a build directory of its own:
#   scripts/sanitize.sh address   AddressSanitizer + UndefinedBehaviorSanitizer, every test
#   scripts/sanitize.sh thread    ThreadSanitizer, the concurrency tests: thread pool, single
#                                 flight, compute queue, mesh cache, shared store, the server
# g++'s sanitizers (the libraries' own code is not instrumented, only quadgrasp's). Any
# report fails the test it appears in (halt_on_error; UBSan does not recover). Prints the
# time each step took.
#   env: QUADGRASP_JOBS (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:?usage: scripts/sanitize.sh address|thread}
jobs=${QUADGRASP_JOBS:-2}
case "$mode" in
  address)
    build=build-asan
    flags="address,undefined"
    # The worker processes and the servers the tests start inherit these.
    export ASAN_OPTIONS="halt_on_error=1:detect_leaks=1:abort_on_error=1"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1"
    export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp"
    tests=()
    targets=()
    ;;
  thread)
    build=build-tsan
    flags="thread"
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1"
    tests=(-R '^(ThreadPool|SingleFlight|ComputeQueue|MeshCache|SharedStore|Server|ImportWorkerPool|Planner.*Workers)')
    # Only the binaries those tests are in, and the server they start.
    targets=(--target core_common_test server_service_test server_http_test core_import_test
             core_planning_test quadgrasp quadgrasp-import)
    ;;
  *)
    echo "scripts/sanitize.sh: address or thread, not '$mode'" >&2
    exit 2
    ;;
esac
start=$(date +%s)
bash scripts/configure.sh "$build" -DQUADGRASP_SANITIZE="$flags" -DQUADGRASP_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$build" -j "$jobs" "${targets[@]}"
built=$(date +%s)
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 1200 "${tests[@]}"
echo "sanitize $mode: build $((built - start)) s, tests $(($(date +%s) - built)) s"
