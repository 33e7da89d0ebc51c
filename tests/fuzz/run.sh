#!/usr/bin/env bash
# Runs the fuzz targets (tests/fuzz/*_fuzz.cc) with clang's libFuzzer, the whole build under
# AddressSanitizer and UndefinedBehaviorSanitizer, each for SECONDS, one after the other.
# Each starts from its committed seeds (corpus/<target>), every earlier finding
# (regressions/<target>), and, where installed, Debian's assimp test models and the
# shipped meshes; its working corpus grows in BUILD/corpus/<target> across runs. A crash,
# a leak, a sanitizer report or a hang (-timeout) is copied to regressions/<target>/ and
# fails the run; fix it, commit the input, and ctest replays it in every build.
#
#   tests/fuzz/run.sh SECONDS [TARGET...]    (default: every target)
#   env: QUADGRASP_FUZZ_BUILD (default build-fuzz), QUADGRASP_JOBS (default 2),
#        QUADGRASP_FUZZ_SEED (libFuzzer's -seed; default random; scripts/test.sh sets 1, so
#        that CI's short run repeats the mutations a local run of the same length made)
# Prints, per target: seconds, executions, coverage (libFuzzer's cov: edges), corpus
# size and what it found. Exits 77 (skipped) without clang.
set -euo pipefail
seconds=${1:?usage: tests/fuzz/run.sh SECONDS [TARGET...]}
shift
here=$(cd "$(dirname "$0")" && pwd)
src=$(cd "$here/../.." && pwd)
build=${QUADGRASP_FUZZ_BUILD:-$src/build-fuzz}
command -v clang++ > /dev/null || { echo "fuzz: clang++ is not installed (scripts/install-deps.sh installs it); skipped"; exit 77; }

generator=()
if command -v ninja > /dev/null && [ ! -f "$build/CMakeCache.txt" ]; then generator=(-G Ninja); fi
mkdir -p "$build"
CC=clang CXX=clang++ cmake -S "$src" -B "$build" "${generator[@]}" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_UNITY_BUILD=ON -DQUADGRASP_FUZZ=ON -DQUADGRASP_BUILD_TESTS=OFF \
  -DQUADGRASP_BUILD_BENCHMARKS=OFF -DQUADGRASP_BUILD_CLIENTS=OFF > "$build/configure.log" 2>&1 ||
  { cat "$build/configure.log"; exit 1; }
cmake --build "$build" --target fuzz_all -j "${QUADGRASP_JOBS:-2}" > "$build/build.log" 2>&1 ||
  { tail -40 "$build/build.log"; exit 1; }

if [ $# -gt 0 ]; then
  targets=("$@")
else
  mapfile -t targets < <(ls "$here/corpus")
fi

# Extra seeds where they are installed: assimp's test models by format, the shipped meshes.
roots=()
for d in /usr/share/assimp/models /usr/share/assimp/models-nonbsd; do [ -d "$d" ] && roots+=("$d"); done
extra_seeds() {  # extra_seeds TARGET DIR
  local format f byte
  case "$1" in
    precheck_stl | precheck_obj | precheck_ply | precheck_off | precheck_glb)
      format=${1#precheck_}
      find "${roots[@]}" "$src/clients/meshes" -iname "*.$format" -size -200k |
        while read -r f; do cp "$f" "$2/model-$(basename "$f")"; done ;;
    assimp)
      byte=0
      for format in stl obj ply off glb; do
        [ ${#roots[@]} -gt 0 ] || break
        find "${roots[@]}" -iname "*.$format" -size -100k | while read -r f; do
          { printf "\\x$(printf %02x $byte)"; cat "$f"; } > "$2/model-$format-$(basename "$f")"
        done
        byte=$((byte + 1))
      done ;;
  esac
}

status=0
printf '%-22s %8s %12s %8s %8s  %s\n' target seconds executions cov corpus found
for t in "${targets[@]}"; do
  bin="$build/fuzz/fuzz_$t"
  [ -x "$bin" ] || { echo "fuzz: no target $t"; status=1; continue; }
  work="$build/corpus/$t"
  artifacts="$build/artifacts/$t"
  mkdir -p "$work" "$artifacts"
  cp "$here/corpus/$t"/* "$work"/ 2> /dev/null || true
  find "$here/regressions/$t" -type f ! -name '.*' -exec cp {} "$work"/ \; 2> /dev/null || true
  extra_seeds "$t" "$work"
  dict=()
  [ -f "$here/dict/$t.dict" ] && dict=(-dict="$here/dict/$t.dict")
  [ -n "${QUADGRASP_FUZZ_SEED:-}" ] && dict+=(-seed="$QUADGRASP_FUZZ_SEED")
  log="$build/$t.log"
  before=$(ls "$artifacts" | wc -l)
  set +e
  LSAN_OPTIONS="suppressions=$here/lsan.supp${LSAN_OPTIONS:+:$LSAN_OPTIONS}" "$bin" "$work" "${dict[@]}" -max_total_time="$seconds" -print_final_stats=1 -timeout=10 \
    -rss_limit_mb=2048 -max_len=65536 -artifact_prefix="$artifacts/" > "$log" 2>&1
  rc=$?
  set -e
  execs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -1)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | cut -d' ' -f2 || true)
  found="nothing"
  if [ "$rc" -ne 0 ] || [ "$(ls "$artifacts" | wc -l)" -gt "$before" ]; then
    status=1
    found="exit $rc: $(grep -m1 -E 'ERROR|SUMMARY|runtime error|deadly signal|Timeout|uncaught' "$log" | cut -c1-120 || true)"
    for a in "$artifacts"/*; do
      [ -f "$a" ] && cp "$a" "$here/regressions/$t/" && found="$found; kept regressions/$t/$(basename "$a")"
    done
    rm -f "$artifacts"/*
  fi
  printf '%-22s %8s %12s %8s %8s  %s\n' "$t" "$seconds" "${execs:-?}" "${cov:-?}" "$(ls "$work" | wc -l)" "$found"
done
exit $status
