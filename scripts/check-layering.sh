#!/usr/bin/env bash
# Fails when a file includes a folder above its own in the pipeline (DESIGN §4: lower
# layers never include higher ones). Each folder lists what it may include besides
# itself; an include names its folder by its path ("core/geometry/quadric_fit.h").
#   scripts/check-layering.sh [SOURCE_DIR]
set -euo pipefail
cd "${1:-$(dirname "$0")/..}"
declare -A allowed=(
  [core/common]=""
  [core/import]="core/common"
  [core/geometry]="core/common"
  [core/segmentation]="core/common core/geometry"
  [core/mechanics]="core/common core/geometry"
  [core/grasp]="core/common core/geometry core/segmentation core/mechanics"
  [core/planning]="core/common core/geometry core/segmentation core/mechanics core/grasp"
  [core/shapes]="core/common"
  [api]="core/common core/import core/geometry core/segmentation core/mechanics core/grasp core/planning"
  [server/service]="api core/common core/import core/geometry core/segmentation core/mechanics core/grasp core/planning"
  [server/http]="server/service api core/common core/import core/geometry core/segmentation core/mechanics core/grasp core/planning"
  [server/cli]="server/http server/service api core/common core/import core/geometry core/segmentation core/mechanics core/grasp core/planning"
  [server/import_worker]="core/common core/import"
  [clients]="core/common core/import core/geometry core/segmentation core/mechanics core/grasp core/planning core/shapes"
)
bad=0
# The layer of each file: the longest folder in the table that holds it.
layer_of() {
  local dir=$1 candidate
  layer=""
  for candidate in "${!allowed[@]}"; do
    if [[ "$dir" == "$candidate" || "$dir" == "$candidate"/* ]] && [ ${#candidate} -gt ${#layer} ]; then layer=$candidate; fi
  done
}
mapfile -t files < <(git ls-files 'core/*' 'api/*' 'server/*' 'clients/*' | grep -E '\.(h|cc|cc\.in)$')
checked=0
for file in "${files[@]}"; do
  layer_of "$(dirname "$file")"
  [ -n "$layer" ] && checked=$((checked + 1))
done
[ $checked -gt 0 ] || { echo "layering: no file checked"; exit 1; }
# One grep over every file: "file:#include "folder/name.h"" per project include.
while IFS= read -r hit; do
  file=${hit%%:*}
  inc=${hit#*:}
  inc=${inc#'#include "'}
  inc=${inc%'"'}
  layer_of "${file%/*}"
  [ -n "$layer" ] || continue
  target=${inc%/*}
  [[ "$target" == "$layer" || "$target" == "$layer"/* ]] && continue
  ok=0
  for a in ${allowed[$layer]}; do [[ "$target" == "$a" || "$target" == "$a"/* ]] && ok=1; done
  if [ $ok -eq 0 ]; then echo "layering: $file includes $inc ($layer may include: ${allowed[$layer]:-nothing else})"; bad=1; fi
done < <(grep -oHE '^#include "(core|api|server|clients)/[^"]+"' "${files[@]}")
[ $bad -eq 0 ] && echo "layering: $checked files, every include points down the pipeline"
exit $bad
