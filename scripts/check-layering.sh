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
checked=0
while IFS= read -r file; do
  dir=$(dirname "$file")
  layer=""
  for candidate in "${!allowed[@]}"; do
    if [[ "$dir" == "$candidate" || "$dir" == "$candidate"/* ]] && [ ${#candidate} -gt ${#layer} ]; then layer=$candidate; fi
  done
  [ -n "$layer" ] || continue
  checked=$((checked + 1))
  while IFS= read -r inc; do
    target=$(dirname "$inc")
    [[ "$target" == "$layer" || "$target" == "$layer"/* ]] && continue
    ok=0
    for a in ${allowed[$layer]}; do [[ "$target" == "$a" || "$target" == "$a"/* ]] && ok=1; done
    if [ $ok -eq 0 ]; then echo "layering: $file includes $inc ($layer may include: ${allowed[$layer]:-nothing else})"; bad=1; fi
  done < <(grep -oE '^#include "(core|api|server|clients)/[^"]+"' "$file" | sed -E 's/#include "([^"]+)"/\1/')
done < <(git ls-files 'core/*' 'api/*' 'server/*' 'clients/*' | grep -E '\.(h|cc|cc\.in)$')
[ $checked -gt 0 ] || { echo "layering: no file checked"; exit 1; }
[ $bad -eq 0 ] && echo "layering: $checked files, every include points down the pipeline"
exit $bad
