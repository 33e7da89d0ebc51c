#!/usr/bin/env bash
# Fails when a C++ file drifts from the repository's .clang-format (clang-format 14,
# Debian 12's). Skips (77) where clang-format is not installed.
#   scripts/check-format.sh [SOURCE_DIR]
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
command -v clang-format >/dev/null || { echo "check-format: clang-format not installed, skipped"; exit 77; }
mapfile -t files < <(git ls-files '*.h' '*.cc' '*.cc.in')
[ ${#files[@]} -gt 0 ] || { echo "check-format: no file"; exit 1; }
drift=()
for f in "${files[@]}"; do
  clang-format --style=file "$f" | cmp -s - "$f" || drift+=("$f")
done
if [ ${#drift[@]} -gt 0 ]; then
  echo "check-format: ${#drift[@]} of ${#files[@]} files differ from .clang-format (run: clang-format -i FILE):"
  printf '  %s\n' "${drift[@]}"
  exit 1
fi
echo "check-format: ${#files[@]} files match .clang-format"
