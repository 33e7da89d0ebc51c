#!/usr/bin/env bash
# The clients against a real server: starts `quadgrasp serve` on a free loopback port,
# runs one client against it, checks the answers, stops the server with SIGTERM and
# checks that it exits 0.
#
#   tests/clients_test.sh BIN_DIR SOURCE_DIR MODE
#     smoke          clients/curl/smoke.sh
#     smoke_api_key  the same with --api-key-file (and the 401 checks)
#     python         clients/python/quadgrasp_client.py under python3 -S
#     cpp            bin/quadgrasp-client-example
# Exits 77 (ctest SKIP_RETURN_CODE) when the quadgrasp binary has no serve command.
# QUADGRASP_PYTHON names the Python 3 to run (tests/CMakeLists.txt sets Debian's: a
# pyenv shim on PATH costs 0.35 s per start, and these tests start Python ~60 times).
set -uo pipefail
python=${QUADGRASP_PYTHON:-python3}
export QUADGRASP_PYTHON=$python
bin=$1
src=$2
mode=$3
mesh=$src/clients/meshes/hourglass.stl
tmp=$(mktemp -d)
server_pid=""

cleanup() {
  if [ -n "$server_pid" ] && kill -0 "$server_pid" 2>/dev/null; then kill -KILL "$server_pid" 2>/dev/null; fi
  rm -rf "$tmp"
}
trap cleanup EXIT
die() {
  echo "clients_test($mode): FAIL: $*" >&2
  if [ -s "$tmp/server.log" ]; then echo "--- server log (last 30 lines)" >&2; tail -n 30 "$tmp/server.log" >&2; fi
  exit 1
}

"$bin/quadgrasp" serve --help >/dev/null 2>&1 || { echo "quadgrasp has no serve command: skipped"; exit 77; }
[ -r "$mesh" ] || die "missing $mesh"

serve_args=(--listen 127.0.0.1:0 --workers 2)
if [ "$mode" = smoke_api_key ]; then
  key=smoke-$RANDOM-$RANDOM-key
  printf '%s\n' "$key" >"$tmp/key"
  serve_args+=(--api-key-file "$tmp/key")
fi

# Port 0: the server picks a free port and logs it ({"event": "listening", "port": N}).
"$bin/quadgrasp" serve "${serve_args[@]}" 2>"$tmp/server.log" &
server_pid=$!
port=""
for _ in $(seq 1 300); do
  kill -0 "$server_pid" 2>/dev/null || die "the server exited before listening"
  port=$("$python" -S -c '
import json, sys
for line in open(sys.argv[1]):
    try:
        e = json.loads(line)
    except ValueError:
        continue
    if e.get("event") == "listening":
        print(e["port"])
        break
' "$tmp/server.log")
  [ -n "$port" ] && break
  sleep 0.1
done
[ -n "$port" ] || die "the server did not log its port within 30 s"
url=http://127.0.0.1:$port
for _ in $(seq 1 100); do
  curl -sf "$url/healthz" >/dev/null 2>&1 && break
  sleep 0.1
done

py_json() {  # py_json FILE EXPR: prints EXPR with d = the JSON in FILE
  "$python" -S -c 'import json, sys; d = json.load(open(sys.argv[1])); print(eval("(" + sys.argv[2] + ")"))' "$1" "$2"
}

case "$mode" in
  smoke)
    bash "$src/clients/curl/smoke.sh" "$url" || die "smoke.sh failed"
    ;;
  smoke_api_key)
    QUADGRASP_API_KEY=$key bash "$src/clients/curl/smoke.sh" "$url" || die "smoke.sh with an API key failed"
    ;;
  python)
    client=("$python" -S "$src/clients/python/quadgrasp_client.py" --url "$url")
    "${client[@]}" plan "$mesh" --unit m --max-grasps 3 --contact-model quadric >"$tmp/plan.json" ||
      die "python client plan: exit $?"
    [ "$(py_json "$tmp/plan.json" "len(d['grasps']) >= 1 and len(d['mesh_id']) == 64")" = True ] ||
      die "python client plan: no grasps in $(head -c 300 "$tmp/plan.json")"
    # The waist of the hourglass (r 20 mm at z = 0) is where it should be held.
    [ "$(py_json "$tmp/plan.json" "abs(d['grasps'][0]['pose']['position'][2]) < 0.005
         and abs(d['grasps'][0]['width'] - 0.04) < 0.006")" = True ] ||
      die "python client plan: the best grasp is not at the waist: $(py_json "$tmp/plan.json" "d['grasps'][0]['pose']")"
    id=$(py_json "$tmp/plan.json" "d['mesh_id']")
    printf '{"pad_width": 0.02}' >"$tmp/gripper.json"
    "${client[@]}" plan "$id" --gripper "$tmp/gripper.json" --max-grasps 1 >"$tmp/plan_id.json" ||
      die "python client plan by mesh id"
    [ "$(py_json "$tmp/plan_id.json" "d['cached'] is True and d['gripper']['pad_width'] == 0.02")" = True ] ||
      die "python client plan by id: not cached or gripper ignored"
    # issue 11: inline JSON flags, the object, support and ranking.
    "${client[@]}" plan "$id" --max-grasps 2 --support lowest --object '{"mass": 0.35}' --rank-by epsilon \
      --gripper '{"max_grip_force": 30}' --pose-tolerance off --gravity 0,0,-9.8 \
      --min-separation '{"position": 0.01}' >"$tmp/plan_object.json" || die "python client plan with an object"
    [ "$(py_json "$tmp/plan_object.json" "d['object']['mass'] == 0.35 and d['rank_by'] == 'epsilon'
         and d['pose_tolerance'] is None and d['gravity'] == [0, 0, -9.8] and d['support']['normal'] == [0, 0, 1]
         and d['min_separation']['position'] == 0.01 and d['gripper']['max_grip_force'] == 30")" = True ] ||
      die "python client plan with an object: $(head -c 400 "$tmp/plan_object.json")"
    "${client[@]}" plan "$mesh" --support lowest --rank-by epsilon --max-grasps 1 >"$tmp/plan_query.json" ||
      die "python client raw plan with support and rank_by"
    [ "$(py_json "$tmp/plan_query.json" "d['rank_by'] == 'epsilon' and 'support' in d")" = True ] ||
      die "python client raw plan: support or rank_by lost"
    "${client[@]}" score "$id" --grasp "$tmp/plan.json" --object '{"density": 1000}' --support lowest \
      >"$tmp/score_object.json" || die "python client score with an object"
    [ "$(py_json "$tmp/score_object.json" "d['object']['mass_from'] == 'density' and 'support' in d")" = True ] ||
      die "python client score with an object: $(head -c 400 "$tmp/score_object.json")"
    "${client[@]}" plan "$id" --gripper '{"pad_width": ' 2>"$tmp/err.txt"
    [ $? -eq 2 ] || die "python client: bad inline JSON must exit 2"
    "${client[@]}" segment "$mesh" --upload json --levels 0.001,0.004 >"$tmp/segment.json" || die "python client segment"
    [ "$(py_json "$tmp/segment.json" "d['mesh_id'] == '$id' and [l['max_error'] for l in d['levels']] == [0.001, 0.004]")" = True ] ||
      die "python client segment: wrong id or levels"
    "${client[@]}" score "$mesh" --grasp "$tmp/plan.json" >"$tmp/score.json" || die "python client score"
    [ "$(py_json "$tmp/score.json" "d['rejected'] is None and d['grasp']['stability_index'] > 0")" = True ] ||
      die "python client score: $(head -c 300 "$tmp/score.json")"
    "${client[@]}" mesh "$id" >/dev/null || die "python client mesh"
    "${client[@]}" delete "$id" || die "python client delete"
    "${client[@]}" mesh "$id" 2>"$tmp/err.txt"
    [ $? -eq 2 ] || die "python client: a deleted mesh must exit 2"
    grep -q 404 "$tmp/err.txt" || die "python client: no 404 in $(cat "$tmp/err.txt")"
    printf 'not a mesh' >"$tmp/bad.stl"
    "${client[@]}" plan "$tmp/bad.stl" 2>"$tmp/err.txt"
    [ $? -eq 2 ] || die "python client: a bad mesh must exit 2"
    grep -q '"status": 422' "$tmp/err.txt" || die "python client: no problem+json 422 in $(cat "$tmp/err.txt")"
    "${client[@]}" version >"$tmp/version.json" || die "python client version"
    "${client[@]}" health >/dev/null || die "python client health"
    # The library, as a library: errors carry the problem+json.
    "$python" -S - "$src/clients/python" "$url" "$mesh" <<'EOF' || die "python client as a library"
import sys
sys.path.insert(0, sys.argv[1])
from quadgrasp_client import Client, MeshArrays, MeshFile, QuadgraspError
client = Client(sys.argv[2], timeout=60)
f = MeshFile.read(sys.argv[3])
raw = client.segment(f)
b64 = client.segment(f, upload="json")
assert raw["mesh_id"] == b64["mesh_id"] and b64["cached"] is True, (raw["mesh_id"], b64["mesh_id"])
try:
    client.plan("0" * 64)
    raise SystemExit("no error for an unknown mesh id")
except QuadgraspError as e:
    assert e.status == 404 and e.request_id and e.title and "send" in e.detail, e.problem
try:
    client.plan(MeshArrays([[0, 0, 0], [1, 0, 0], [0, 1, 0]], [[0, 1, 7]]))
    raise SystemExit("no error for a face index out of range")
except QuadgraspError as e:
    assert e.status in (400, 422), e.problem
unreachable = Client("http://127.0.0.1:9", timeout=5)
try:
    unreachable.health()
    raise SystemExit("no error for an unreachable server")
except QuadgraspError as e:
    assert e.status == 0, e
print("library ok")
EOF
    # Nothing outside the standard library: the module imports with site disabled and
    # only standard modules loaded.
    "$python" -S -c '
import sys
sys.path.insert(0, sys.argv[1])
import quadgrasp_client
bad = [m for m, mod in sys.modules.items() if getattr(mod, "__file__", None) and "-packages" in mod.__file__]
assert not bad, bad
' "$src/clients/python" || die "python client imports a non-standard module"
    ;;
  cpp)
    "$bin/quadgrasp-client-example" --url "$url" --unit m "$mesh" >"$tmp/out.txt" 2>"$tmp/err.txt" ||
      die "C++ example: exit $? $(cat "$tmp/err.txt")"
    cat "$tmp/out.txt"
    grep -q '^best grasp: rank ' "$tmp/out.txt" || die "C++ example: no best grasp"
    grep -q 'again by mesh_id: cached true' "$tmp/out.txt" || die "C++ example: second plan not cached"
    printf 'not a mesh' >"$tmp/bad.stl"
    "$bin/quadgrasp-client-example" --url "$url" "$tmp/bad.stl" 2>"$tmp/err.txt"
    [ $? -eq 2 ] || die "C++ example: a bad mesh must exit 2"
    grep -q '422' "$tmp/err.txt" || die "C++ example: no 422 in $(cat "$tmp/err.txt")"
    ;;
  *)
    die "unknown mode $mode"
    ;;
esac

kill -TERM "$server_pid"
wait "$server_pid"
status=$?
server_pid=""
[ "$status" -eq 0 ] || die "the server exited $status after SIGTERM (expected 0)"
echo "clients_test($mode): passed"
