#!/usr/bin/env bash
# The shipped examples (clients/meshes) are what quadgrasp-make-examples writes today,
# byte for byte, each under 600 KB; the README's picture is there and under 1 MB.
#   tests/example_meshes_test.sh BIN_DIR SOURCE_DIR
set -uo pipefail
bin=$1
src=$2
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
failed=0
"$bin/quadgrasp-make-examples" "$tmp" || { echo "FAIL: quadgrasp-make-examples"; exit 1; }
for f in "$tmp"/*.stl; do
  name=$(basename "$f")
  shipped=$src/clients/meshes/$name
  if [ ! -f "$shipped" ]; then
    echo "FAIL: clients/meshes/$name is missing (cmake --build build --target example-meshes)"; failed=1
  elif ! cmp -s "$f" "$shipped"; then
    echo "FAIL: clients/meshes/$name differs from what quadgrasp-make-examples writes (cmake --build build --target example-meshes)"; failed=1
  fi
  size=$(stat -c %s "$f")
  [ "$size" -lt 614400 ] || { echo "FAIL: $name is $size bytes (over 600 KB)"; failed=1; }
  grep -q "$name" "$src/clients/meshes/README.md" || { echo "FAIL: clients/meshes/README.md does not list $name"; failed=1; }
done
for shipped in "$src"/clients/meshes/*.stl; do
  [ -f "$tmp/$(basename "$shipped")" ] || { echo "FAIL: clients/meshes/$(basename "$shipped") is not made by quadgrasp-make-examples"; failed=1; }
done
svg=$src/clients/meshes/pet_bottle_grasp.svg
if [ ! -f "$svg" ]; then
  echo "FAIL: $svg is missing"; failed=1
else
  size=$(stat -c %s "$svg")
  [ "$size" -lt 1048576 ] || { echo "FAIL: pet_bottle_grasp.svg is $size bytes (over 1 MB)"; failed=1; }
  # The renderer still runs on the shipped bottle (its output depends on the planner, so
  # it is not compared byte for byte).
  "$bin/quadgrasp-render-svg" "$src/clients/meshes/pet_bottle.stl" "$tmp/grasp.svg" --table >/dev/null ||
    { echo "FAIL: quadgrasp-render-svg on pet_bottle.stl"; failed=1; }
  grep -q '<svg' "$tmp/grasp.svg" 2>/dev/null || { echo "FAIL: quadgrasp-render-svg wrote no SVG"; failed=1; }
fi
[ "$failed" -eq 0 ] && echo "example meshes: up to date"
exit "$failed"
