#!/usr/bin/env bash
# The OpenAPI document (api/openapi.json) through an independent linter, Redocly's CLI with
# its recommended rules (issue 15): no error allowed. Fetched from the npm registry by npx
# on first use (pinned; cached after); skipped (77) where npx or the registry is missing.
# The one warning left: the document names no licence, because the project has none yet.
#   tests/api/openapi_lint.sh SOURCE_DIR
set -uo pipefail
src=${1:-$(dirname "$0")/../..}
command -v npx > /dev/null || { echo "openapi_lint: no npx (Node.js); skipped"; exit 77; }
out=$(timeout 300 npx --yes @redocly/cli@2.83.0 lint --format=summary "$src/api/openapi.json" 2>&1)
status=$?
if ! grep -q "validating" <<< "$out"; then
  echo "openapi_lint: could not run @redocly/cli (no registry?); skipped"
  echo "$out" | tail -5
  exit 77
fi
grep -E '^(error|warning) ' <<< "$out"
if [ $status -ne 0 ] || grep -q '^error ' <<< "$out"; then
  echo "$out" | tail -20
  exit 1
fi
echo "openapi_lint: no errors"
