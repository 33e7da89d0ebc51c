#!/usr/bin/env bash
# Smoke test of a running quadgrasp service: every route once, one error of each kind.
#
#   clients/curl/smoke.sh [BASE_URL]          (default http://127.0.0.1:8080)
#
# Environment:
#   QUADGRASP_API_KEY    sent as "Authorization: Bearer <key>" (and a request without it
#                        must then get 401)
#   QUADGRASP_SMOKE_MESH a binary STL in metres to use (default: clients/meshes/hourglass.stl)
#   QUADGRASP_SMOKE_TIMEOUT  seconds per request (default 60)
#   QUADGRASP_PYTHON     the Python 3 to run (default python3 on PATH)
#
# Needs bash, curl and python3 (run with -S: standard library only, for JSON). Prints one
# line per check, then "N passed, M failed"; exits 1 if any check failed.
set -uo pipefail

base=${1:-http://127.0.0.1:8080}
base=${base%/}
here=$(cd "$(dirname "$0")" && pwd)
mesh=${QUADGRASP_SMOKE_MESH:-$here/../meshes/hourglass.stl}
timeout=${QUADGRASP_SMOKE_TIMEOUT:-60}

python=${QUADGRASP_PYTHON:-python3}
for tool in curl "$python"; do
  command -v "$tool" >/dev/null || { echo "smoke: $tool is required" >&2; exit 1; }
done
[ -r "$mesh" ] || { echo "smoke: cannot read the mesh $mesh (set QUADGRASP_SMOKE_MESH)" >&2; exit 1; }

tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
passed=0
failed=0

pass() { passed=$((passed + 1)); echo "ok    $1"; }
fail() {
  failed=$((failed + 1))
  echo "FAIL  $1: $2"
  if [ -s "$tmp/body" ]; then echo "      body: $(head -c 400 "$tmp/body")"; fi
}

auth=()
if [ -n "${QUADGRASP_API_KEY:-}" ]; then auth=(-H "Authorization: Bearer $QUADGRASP_API_KEY"); fi

# req METHOD PATH [curl arguments...]: the answer's body in $tmp/body, its headers in
# $tmp/headers, its status in $status (000 when there was no answer).
req() {
  local method=$1 path=$2
  shift 2
  : >"$tmp/body"
  : >"$tmp/headers"
  status=$(curl -sS -X "$method" -o "$tmp/body" -D "$tmp/headers" -w '%{http_code}' \
    --max-time "$timeout" -H 'Expect:' "${auth[@]}" "$@" "$base$path" 2>"$tmp/curl_err") || true
  [ -n "$status" ] || status=000
}

# expect NAME STATUS: the last answer had this status.
expect() {
  local name=$1 want=$2
  if [ "$status" = "$want" ]; then
    pass "$name -> $status"
    return 0
  fi
  fail "$name" "expected HTTP $want, got $status $(cat "$tmp/curl_err" 2>/dev/null)"
  return 1
}

# py EXPR: evaluates a Python expression with d = the last answer's JSON, h = its
# headers (lower-case names); prints the value.
py() {
  "$python" -S - "$tmp/body" "$tmp/headers" "$1" <<'EOF'
import json, sys
body, headers, expr = sys.argv[1:4]
h = {}
for line in open(headers, encoding="latin-1"):
    if ":" in line:
        k, v = line.split(":", 1)
        h[k.strip().lower()] = v.strip()
try:
    d = json.load(open(body, encoding="utf-8"))
except ValueError:
    d = None
try:
    print(eval(expr))
except Exception as e:
    print("error: %s: %s" % (type(e).__name__, e))
EOF
}

# check NAME EXPR: the expression (see py) is true of the last answer.
check() {
  local name=$1 expr=$2 got
  got=$(py "bool($expr)")
  if [ "$got" = True ]; then pass "$name"; else fail "$name" "expected $expr ($got)"; fi
}

# problem NAME STATUS: the last answer is application/problem+json with this status.
problem() {
  local name=$1 want=$2
  expect "$name" "$want" || return
  check "$name is problem+json" \
    "h.get('content-type', '').startswith('application/problem+json') and d['status'] == $want
     and all(k in d for k in ('type', 'title', 'detail', 'request_id'))"
}

# JSON bodies built from the STL (standard library only).
"$python" -S - "$mesh" "$tmp" <<'EOF' || { echo "smoke: cannot read $mesh as a binary STL" >&2; exit 1; }
import base64, json, struct, sys
path, out = sys.argv[1], sys.argv[2]
data = open(path, "rb").read()
(n,) = struct.unpack_from("<I", data, 80)
assert len(data) == 84 + 50 * n, "not a binary STL"
vertices, faces = [], []
for i in range(n):
    v = struct.unpack_from("<9f", data, 84 + 50 * i + 12)
    faces.append([len(vertices), len(vertices) + 1, len(vertices) + 2])
    vertices += [list(v[0:3]), list(v[3:6]), list(v[6:9])]
b64 = {"format": "stl", "data": base64.b64encode(data).decode("ascii")}
arrays = {"vertices": vertices, "faces": faces}
json.dump({"mesh": b64, "levels": [0.001, 0.002, 0.004, 0.008]}, open(out + "/segment_b64.json", "w"))
json.dump({"mesh": arrays, "max_grasps": 3}, open(out + "/plan_arrays.json", "w"))
json.dump({"mesh": b64, "max_grasps": 3, "contact_model": "quadric"}, open(out + "/plan_b64.json", "w"))
EOF

json=(-H 'Content-Type: application/json')
stl=(-H 'Content-Type: model/stl' --data-binary "@$mesh")

echo "smoke: $base with $(basename "$mesh")"

# --- health and documents -----------------------------------------------------------
req GET /healthz
if [ "$status" = 000 ]; then
  fail "GET /healthz" "no answer from $base: is the server running? $(cat "$tmp/curl_err")"
  echo "$passed passed, $failed failed"
  exit 1
fi
expect "GET /healthz" 200
req GET /readyz
expect "GET /readyz" 200
req GET /v1/version
expect "GET /v1/version" 200 && check "version answer has a version" "isinstance(d, dict) and 'version' in d"
req GET /openapi.json
expect "GET /openapi.json" 200 &&
  check "openapi.json is OpenAPI 3 with the /v1 routes" \
    "str(d['openapi']).startswith('3.') and all(p in d['paths'] for p in
     ('/v1/segment', '/v1/plan', '/v1/score', '/v1/meshes/{id}'))"

# --- segment: raw STL, then the same mesh as base64 JSON (same id, from the cache) -----
req POST '/v1/segment?unit=m' "${stl[@]}" -H 'X-Request-Id: smoke-segment-raw'
if expect "POST /v1/segment (raw STL)" 200; then
  check "segment answer has mesh_id, mesh, levels, warnings" \
    "len(d['mesh_id']) == 64 and d['mesh']['faces'] > 0 and len(d['levels']) == 4
     and all(len(l['clusters']) > 0 for l in d['levels'])
     and isinstance(d['warnings'], list) and all(isinstance(w, str) for w in d['warnings'])"
  check "X-Request-Id is echoed" "h.get('x-request-id') == 'smoke-segment-raw'"
  mesh_id=$(py "d['mesh_id']")
fi
mesh_id=${mesh_id:-unknown}
req POST /v1/segment "${json[@]}" --data-binary "@$tmp/segment_b64.json"
expect "POST /v1/segment (JSON, base64)" 200 &&
  check "base64 JSON gives the raw upload's mesh_id, from the cache" \
    "d['mesh_id'] == '$mesh_id' and d['cached'] is True"
req POST /v1/segment "${json[@]}" -d "{\"mesh_id\": \"$mesh_id\"}"
expect "POST /v1/segment (JSON, mesh_id)" 200 &&
  check "segment by mesh_id is cached" "d['mesh_id'] == '$mesh_id' and d['cached'] is True"

# --- plan: raw, base64, vertices/faces, mesh_id ------------------------------------
req POST '/v1/plan?unit=m&max_grasps=3' "${stl[@]}"
expect "POST /v1/plan (raw STL)" 200 &&
  check "plan answer has grasps ranked by stability_index" \
    "d['mesh_id'] == '$mesh_id' and 1 <= len(d['grasps']) <= 3 and d['grasps'][0]['stability_index'] > 0
     and [g['rank'] for g in d['grasps']] == list(range(d['grasps'][0]['rank'], d['grasps'][0]['rank'] + len(d['grasps'])))
     and all(a['stability_index'] >= b['stability_index'] for a, b in zip(d['grasps'], d['grasps'][1:]))
     and len(d['grasps'][0]['contacts']) == 2
     and len(d['grasps'][0]['pose']['matrix']) == 16 and d['stats']['returned'] == len(d['grasps'])
     and isinstance(d['warnings'], list) and not any(w.startswith('no grasp') for w in d['warnings'])"
cp "$tmp/body" "$tmp/plan_raw.json"
req POST /v1/plan "${json[@]}" --data-binary "@$tmp/plan_b64.json"
expect "POST /v1/plan (JSON, base64)" 200 &&
  check "plan (base64) same mesh, cached" "d['mesh_id'] == '$mesh_id' and d['cached'] is True and len(d['grasps']) > 0"
req POST /v1/plan "${json[@]}" --data-binary "@$tmp/plan_arrays.json"
expect "POST /v1/plan (JSON, vertices/faces)" 200 &&
  check "plan (vertices/faces) same mesh_id" "d['mesh_id'] == '$mesh_id' and len(d['grasps']) > 0"
req POST /v1/plan "${json[@]}" -d "{\"mesh_id\": \"$mesh_id\", \"max_grasps\": 1, \"gripper\": {\"pad_width\": 0.02}}"
expect "POST /v1/plan (JSON, mesh_id)" 200 &&
  check "plan by mesh_id uses the request's gripper" \
    "d['cached'] is True and len(d['grasps']) == 1 and abs(d['gripper']['pad_width'] - 0.02) < 1e-12"

# The object on a table in one word, its weight from the query; then the JSON form.
req POST '/v1/plan?support=lowest&mass=0.35&max_grasps=2' "${stl[@]}"
expect "POST /v1/plan?support=lowest&mass=0.35 (raw STL)" 200 &&
  check "plan echoes the object, gravity and the support plane" \
    "d['object']['mass'] == 0.35 and d['gravity'] == [0, 0, -9.81] and d['support']['normal'] == [0, 0, 1]
     and d['rank_by'] == 'stability_index' and len(d['grasps']) >= 1"
req POST /v1/plan "${json[@]}" -d "{\"mesh_id\": \"$mesh_id\", \"max_grasps\": 1, \"object\": {\"density\": 1000},
  \"gripper\": {\"max_grip_force\": 30}, \"pose_tolerance\": null, \"rank_by\": \"epsilon\"}"
expect "POST /v1/plan (JSON, object density, max_grip_force)" 200 &&
  check "plan resolves the density against the mesh's volume" \
    "d['object']['mass_from'] == 'density' and abs(d['object']['mass'] - 1000 * d['object']['volume']) < 1e-9
     and d['pose_tolerance'] is None and d['gripper']['max_grip_force'] == 30"
req POST /v1/plan "${json[@]}" -d "{\"mesh_id\": \"$mesh_id\", \"rank_by\": \"required_grip_force\"}"
problem "400 rank_by required_grip_force without an object" 400 &&
  check "400 names rank_by" "d['detail'].startswith('rank_by: ')"

# --- score: the top grasp of the raw plan, by mesh_id, base64 and vertices/faces -----
"$python" -S - "$tmp" "$mesh_id" <<'EOF'
import json, sys
out, mesh_id = sys.argv[1], sys.argv[2]
try:
    grasp = json.load(open(out + "/plan_raw.json"))["grasps"][0]
except (ValueError, KeyError, IndexError):
    grasp = {"pose": {"position": [0, 0, 0], "orientation": [0, 0, 0, 1]}}
json.dump({"mesh_id": mesh_id, "grasp": grasp}, open(out + "/score_id.json", "w"))
for name, src in (("b64", "plan_b64.json"), ("arrays", "plan_arrays.json")):
    json.dump({"mesh": json.load(open(out + "/" + src))["mesh"], "grasp": {"pose": grasp["pose"]}},
              open(out + "/score_%s.json" % name, "w"))
json.dump(grasp.get("stability_index", 0), open(out + "/index.json", "w"))
EOF
index=$(cat "$tmp/index.json")
req POST /v1/score "${json[@]}" --data-binary "@$tmp/score_id.json"
expect "POST /v1/score (JSON, mesh_id)" 200 &&
  check "score of the top grasp reproduces its index" \
    "d['rejected'] is None and abs(d['grasp']['stability_index'] - $index) <= 1e-6 + 1e-3 * $index
     and isinstance(d['warnings'], list)"
req POST /v1/score "${json[@]}" --data-binary "@$tmp/score_b64.json"
expect "POST /v1/score (JSON, base64)" 200 &&
  check "score (base64) has a grasp without source" "d['mesh_id'] == '$mesh_id' and d['grasp']['source'] is None"
# A score needs a grasp, which a raw body cannot carry: the contract takes JSON only.
req POST /v1/score "${stl[@]}"
problem "POST /v1/score (raw STL) is refused" 415
req POST /v1/score "${json[@]}" --data-binary "@$tmp/score_arrays.json"
expect "POST /v1/score (JSON, vertices/faces)" 200 &&
  check "score (vertices/faces) same mesh_id" "d['mesh_id'] == '$mesh_id' and len(d['grasp']['contacts']) == 2"

# --- metrics ----------------------------------------------------------------------
req GET /metrics
expect "GET /metrics" 200 &&
  check "metrics are Prometheus text with the contract's names" \
    "all(m in open('$tmp/body').read() for m in ('quadgrasp_requests_total', 'quadgrasp_request_duration_seconds',
     'quadgrasp_cache_hits_total', 'quadgrasp_cache_misses_total', 'quadgrasp_cache_bytes',
     'quadgrasp_segmentations_total', 'quadgrasp_queue_depth', 'quadgrasp_workers'))"

# --- meshes: GET, DELETE, then 404 --------------------------------------------------
req GET "/v1/meshes/$mesh_id"
expect "GET /v1/meshes/{id}" 200 && check "mesh answer names the mesh" "d['mesh_id'] == '$mesh_id'"
req DELETE "/v1/meshes/$mesh_id"
if [ "$status" = 200 ] || [ "$status" = 204 ]; then pass "DELETE /v1/meshes/{id} -> $status"; else
  fail "DELETE /v1/meshes/{id}" "expected HTTP 200 or 204, got $status"; fi
req GET "/v1/meshes/$mesh_id"
problem "GET /v1/meshes/{id} after DELETE" 404
req POST /v1/plan "${json[@]}" -d "{\"mesh_id\": \"$mesh_id\"}"
problem "POST /v1/plan by a deleted mesh_id" 404 &&
  check "404 tells the client to send the mesh" "'send' in d['detail']"

# --- one error of each kind ---------------------------------------------------------
req POST /v1/plan "${json[@]}" -H 'X-Request-Id: smoke-bad-json' -d '{"mesh_id": '
problem "400 bad JSON" 400 && check "400 carries the request id" "d['request_id'] == 'smoke-bad-json'"
req POST /v1/plan "${json[@]}" -d "{\"mesh_id\": \"$(printf '0%.0s' {1..64})\"}"
problem "404 unknown mesh id" 404
req GET /v1/plan
problem "405 wrong method (GET /v1/plan)" 405
# Announced far over any sane --max-body-bytes; only one byte is sent, the server must
# refuse from the header.
req POST /v1/plan -H 'Content-Type: model/stl' -H 'Content-Length: 900000000' --data-binary 'x'
problem "413 too large (Content-Length 900 MB)" 413
req POST /v1/plan -H 'Content-Type: text/plain' --data-binary "@$mesh"
problem "415 wrong content type (text/plain)" 415
req POST /v1/plan -H 'Content-Type: model/stl' --data-binary 'these bytes are not a mesh'
problem "422 bad mesh" 422

if [ -n "${QUADGRASP_API_KEY:-}" ]; then
  saved=("${auth[@]}")
  auth=()
  req GET /v1/version
  problem "401 without the API key" 401
  auth=(-H "Authorization: Bearer not-$QUADGRASP_API_KEY")
  req GET /v1/version
  problem "401 with a wrong API key" 401
  req GET /healthz
  expect "GET /healthz needs no key" 200
  auth=("${saved[@]}")
fi

echo "$passed passed, $failed failed"
[ "$failed" -eq 0 ]
