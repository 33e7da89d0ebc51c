#!/usr/bin/env bash
# Fails when a C++ file drifts from the repository's .clang-format (clang-format 14,
# Debian 12's). Skips (77) where clang-format is not installed. One clang-format process
# checks every tracked file (--dry-run --Werror names each line that would change).
#   scripts/check-format.sh [SOURCE_DIR]
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
command -v clang-format >/dev/null || { echo "check-format: clang-format not installed, skipped"; exit 77; }
mapfile -t files < <(git ls-files '*.h' '*.cc' '*.cc.in')
[ ${#files[@]} -gt 0 ] || { echo "check-format: no file"; exit 1; }
report=$(clang-format --style=file --dry-run --Werror "${files[@]}" 2>&1) && status=0 || status=$?
if [ "$status" -ne 0 ]; then
  mapfile -t drift < <(sed -n 's/^\([^:]*\):[0-9]*:[0-9]*: error: code should be clang-formatted.*/\1/p' <<<"$report" | sort -u)
  if [ ${#drift[@]} -eq 0 ]; then
    echo "check-format: clang-format failed (exit $status):"
    echo "$report" | head -n 20
    exit 1
  fi
  echo "check-format: ${#drift[@]} of ${#files[@]} files differ from .clang-format (run: clang-format -i FILE):"
  printf '  %s\n' "${drift[@]}"
  exit 1
fi
echo "check-format: ${#files[@]} files match .clang-format"
