#!/usr/bin/env bash
# The test suite under sanitizers (issue 15), each in a build directory of its own:
#   scripts/sanitize.sh address   AddressSanitizer + UndefinedBehaviorSanitizer, every test
#   scripts/sanitize.sh thread    ThreadSanitizer, the concurrency tests: thread pool, single
#                                 flight, compute queue, mesh cache, shared store, the server,
#                                 the planner's workers, the refit's face moments,
#                                 segmentation on a pool,
#                                 with cpp-httplib rebuilt instrumented (scripts/tsan-httplib.sh)
# g++'s sanitizers (the other libraries' own code is not instrumented, only quadgrasp's). Any
# report fails the test it appears in (halt_on_error; UBSan does not recover), and every
# process's reports, the servers' and import workers' too (whose stderr the tests keep or
# drop), are written under BUILD/reports: any file there fails the run. Prints the time
# each step took.
#   env: QUADGRASP_JOBS (default 2)
set -euo pipefail
cd "$(dirname "$0")/.."
mode=${1:?usage: scripts/sanitize.sh address|thread}
jobs=${QUADGRASP_JOBS:-2}
case "$mode" in
  address)
    build=build-asan
    flags="address,undefined"
    # The servers the tests start and their import workers inherit these. Leak checks are
    # ASan's default; not named here, so that the worker's own default (none: its limits
    # leave LeakSanitizer no descriptors) is not overridden.
    export ASAN_OPTIONS="halt_on_error=1:abort_on_error=1:log_path=$PWD/$build/reports/asan"
    export UBSAN_OPTIONS="halt_on_error=1:print_stacktrace=1:log_path=$PWD/$build/reports/ubsan"
    export LSAN_OPTIONS="suppressions=$PWD/tests/fuzz/lsan.supp"
    tests=()
    targets=()
    ;;
  thread)
    build=build-tsan
    flags="thread"
    export TSAN_OPTIONS="halt_on_error=1:second_deadlock_stack=1:log_path=$PWD/$build/reports/tsan"
    tests=(-R '^([A-Za-z]+/)?(ThreadPool|SingleFlight|ComputeQueue|MeshCache|SharedStore|Server|ImportWorkerPool|Planner.*Workers|FaceMoments|EvaluationCache|FaceClustering.ThePool|Segmentation.ThePool)')
    # Only the binaries those tests are in, and the server they start.
    targets=(--target core_common_test server_service_test server_http_test core_import_test
             core_grasp_test core_planning_test core_segmentation_test quadgrasp
             quadgrasp-import)
    ;;
  *)
    echo "scripts/sanitize.sh: address or thread, not '$mode'" >&2
    exit 2
    ;;
esac
start=$(date +%s)
if [[ $mode == thread ]]; then
  # The server's threads run inside httplib: TSan must see its synchronisation too.
  bash scripts/tsan-httplib.sh "$build/httplib-tsan"
  export LD_LIBRARY_PATH="$PWD/$build/httplib-tsan${LD_LIBRARY_PATH:+:$LD_LIBRARY_PATH}"
fi
bash scripts/configure.sh "$build" -DQUADGRASP_SANITIZE="$flags" -DQUADGRASP_BUILD_BENCHMARKS=OFF > /dev/null
cmake --build "$build" -j "$jobs" "${targets[@]}"
built=$(date +%s)
if [[ $mode == thread && $(ldd "$build/bin/quadgrasp") != *"$build/httplib-tsan/libcpp-httplib"* ]]; then
  echo "scripts/sanitize.sh: $build/bin/quadgrasp does not load the instrumented httplib" >&2
  exit 1
fi
rm -rf "$build/reports" && mkdir -p "$build/reports"
status=0
ctest --test-dir "$build" --output-on-failure -j "$jobs" --timeout 1200 "${tests[@]}" || status=$?
echo "sanitize $mode: build $((built - start)) s, tests $(($(date +%s) - built)) s"
# A report has a SUMMARY (ASan, LSan, TSan, UBSan) or an ERROR line; LeakSanitizer's list
# of the suppressions it used (tests/fuzz/lsan.supp, in-process assimp) is not one.
reports=$(grep -l -E '^SUMMARY: |ERROR: |runtime error: ' "$build/reports"/* 2>/dev/null || true)
if [[ -n $reports ]]; then
  for report in $reports; do
    echo "== $report"
    cat "$report"
  done
  echo "scripts/sanitize.sh: $(echo "$reports" | wc -l) sanitizer report(s), above" >&2
  exit 1
fi
exit "$status"
