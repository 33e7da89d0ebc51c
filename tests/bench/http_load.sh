#!/usr/bin/env bash
# Load benchmark of `quadgrasp serve` with wrk (DESIGN §5: warm plan requests over HTTP
# on 2 cores, first bar 100/s, target 500/s). Starts its own server on a free loopback
# port, then
#   1. warm: plans of one mesh by mesh_id, CONNECTIONS connections for DURATION (the
#      same request again and again: core's plan memo answers most of them);
#   2. warm, every request pads of a different width: each one planned from scratch;
#   2b. warm, every request a table at a different height (the same gripper: each one
#      planned, the contacts from the mesh's evaluation cache, the collisions computed);
#   2c. warm, every request fingers of a different length (another hand with the same
#      pads: the contacts from the evaluation cache, every collision check computed);
#   3. cold: segment+plan of meshes the server has never seen (raw STL, each request a
#      different copy of the bottle), COLD_CONNECTIONS connections for DURATION;
# and prints requests/s, latencies and errors of each, with the machine's state before
# and after (cpu_capacity.py: on a VM the cores come and go). Run it by hand; the
# figures go to the README with the machine they ran on.
#
#   tests/bench/http_load.sh [BUILD_DIR]        (default: build)
#   env: WORKERS=2 CONNECTIONS=64 COLD_CONNECTIONS=4 DURATION=10s RINGS=200 SEGMENTS=48
set -euo pipefail
build=${1:-build}
bin="$build/bin/quadgrasp"
[ -x "$bin" ] || { echo "no $bin: build the quadgrasp target first" >&2; exit 1; }
command -v wrk > /dev/null || { echo "wrk is not installed (apt-get install wrk)" >&2; exit 1; }
workers=${WORKERS:-2}
connections=${CONNECTIONS:-64}
cold_connections=${COLD_CONNECTIONS:-4}
duration=${DURATION:-10s}
work=$(mktemp -d)
server_pid=
cleanup() {
  if [ -n "$server_pid" ]; then kill "$server_pid" 2> /dev/null || true; wait "$server_pid" 2> /dev/null || true; fi
  rm -rf "$work"
}
trap cleanup EXIT

# A PET-bottle-like surface of revolution (body, grip waist, shoulder, neck), closed by
# flat caps, in metres; copy k is moved k µm along x so that every copy is a new mesh.
python3 - "$work" "${RINGS:-200}" "${SEGMENTS:-48}" 128 << 'PY'
import math, struct, sys
out, rings, segments, copies = sys.argv[1], int(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
def radius(z):  # metres, z in [0, 0.23]
    r = 0.034 - 0.006 * math.exp(-((z - 0.09) / 0.015) ** 2)  # the waist at z = 90 mm
    if z > 0.17: r = 0.012 + (0.034 - 0.012) * max(0.0, (0.21 - z) / 0.04) ** 0.8
    return r
zs = [0.23 * i / rings for i in range(rings + 1)]
ring = [[(radius(z) * math.cos(2 * math.pi * s / segments), radius(z) * math.sin(2 * math.pi * s / segments), z)
         for s in range(segments)] for z in zs]
tris = []
for i in range(rings):
    for s in range(segments):
        a, b = ring[i][s], ring[i][(s + 1) % segments]
        c, d = ring[i + 1][s], ring[i + 1][(s + 1) % segments]
        tris += [(a, b, d), (a, d, c)]
for s in range(segments):  # caps
    tris.append(((0, 0, 0), ring[0][(s + 1) % segments], ring[0][s]))
    tris.append(((0, 0, zs[-1]), ring[-1][s], ring[-1][(s + 1) % segments]))
for k in range(copies):
    dx = 1e-6 * k
    with open(f"{out}/bottle{k}.stl", "wb") as f:
        f.write(b"quadgrasp http_load".ljust(80, b" ") + struct.pack("<I", len(tris)))
        for t in tris:
            f.write(struct.pack("<3f", 0, 0, 0))
            for p in t: f.write(struct.pack("<3f", p[0] + dx, p[1], p[2]))
            f.write(b"\0\0")
print(f"mesh: {len(tris)} faces, {copies} copies", file=sys.stderr)
PY

"$bin" serve --listen 127.0.0.1:0 --workers "$workers" --queue 256 2> "$work/server.log" &
server_pid=$!
port=
for _ in $(seq 100); do
  port=$(sed -n 's/.*"event":"listening".*"port":\([0-9]*\).*/\1/p' "$work/server.log" | head -1)
  [ -n "$port" ] && break
  sleep 0.05
done
[ -n "$port" ] || { cat "$work/server.log" >&2; exit 1; }
url="http://127.0.0.1:$port"
echo "server: $bin, --workers $workers, port $port; $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"
here=$(dirname "$0")
capacity() { python3 "$here/cpu_capacity.py" 2>&1 || echo "cpu capacity: not measured"; }
capacity_before=$(capacity)
echo "before: $capacity_before"

first=$(curl -s -o "$work/first.json" -w '%{time_total}' -H 'Content-Type: model/stl' --data-binary @"$work/bottle0.stl" "$url/v1/plan")
mesh_id=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['mesh_id'])" "$work/first.json")
plan_ms=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['timing_ms'])" "$work/first.json")
echo "first (cold) plan of the mesh: ${first} s; timing_ms $plan_ms"
one=$(curl -s -o "$work/warm.json" -w '%{time_total}' -H 'Content-Type: application/json' -d "{\"mesh_id\":\"$mesh_id\"}" "$url/v1/plan")
echo "one warm plan by mesh_id: ${one} s; timing_ms $(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['timing_ms'])" "$work/warm.json")"

cat > "$work/warm.lua" << LUA
wrk.method = "POST"
wrk.body = '{"mesh_id":"$mesh_id"}'
wrk.headers["Content-Type"] = "application/json"
LUA
# A script that sends, each request, one gripper field at a new value: BASE plus a
# tenth of a micrometre per request ($1 file, $2 field, $3 base, $4 what the comment says).
# Steps that small leave the faces under a pad as they were: a cache keyed by anything
# coarser than the exact numbers would be measured here as a speed-up no fleet sees
# (see BM_PlanNewQuestion in planner_bench.cc).
gripper_field_lua() {
  cat > "$1" << LUA
-- $4
local threads = 0
function setup(thread) thread:set("first", threads * 100000); threads = threads + 1 end
function init(args) counter = first or 0 end
function request()
  counter = counter + 1
  local value = $3 + (counter % 200000) * 0.0000001
  return wrk.format("POST", "/v1/plan", {["Content-Type"] = "application/json"},
                    '{"mesh_id":"$mesh_id","gripper":{"$2":' .. string.format("%.7f", value) .. '}}')
end
LUA
}
gripper_field_lua "$work/varied.lua" pad_width 0.02 \
  "Pads of a different width each request: nothing of one plan (memo, evaluation cache) serves the next."
gripper_field_lua "$work/fingers.lua" finger_length 0.06 \
  "Fingers of a different length each request, the same pads: the contacts are shared."
cat > "$work/tables.lua" << LUA
-- A table at a different height each request (a tenth of a millimetre apart).
local threads = 0
function setup(thread) thread:set("first", threads * 100000); threads = threads + 1 end
function init(args) counter = first or 0 end
function request()
  counter = counter + 1
  local z = -0.0001 * (counter % 200000)
  return wrk.format("POST", "/v1/plan", {["Content-Type"] = "application/json"},
                    '{"mesh_id":"$mesh_id","obstacles":[{"type":"plane","point":[0,0,' ..
                    string.format("%.4f", z) .. '],"normal":[0,0,1]}]}')
end
LUA
cat > "$work/cold.lua" << LUA
-- Each request a mesh the server has not seen: copies 1..127, the threads 64 apart.
local threads = 0
function setup(thread) thread:set("first", threads * 64); threads = threads + 1 end
function init(args)
  counter = first or 0
  bodies = {}
  for k = 1, 127 do
    local f = assert(io.open("$work/bottle" .. k .. ".stl", "rb")); bodies[k] = f:read("*a"); f:close()
  end
end
function request()
  counter = counter + 1
  return wrk.format("POST", "/v1/plan", {["Content-Type"] = "model/stl"}, bodies[counter % 127 + 1])
end
LUA

report() {  # $1: label, $2: wrk output
  local rps errors non2xx
  rps=$(grep 'Requests/sec' <<< "$2" | awk '{print $2}')
  errors=$(grep 'Socket errors' <<< "$2" | sed 's/.*Socket errors: //' || true)
  non2xx=$(grep 'Non-2xx' <<< "$2" | awk '{print $NF}' || true)
  echo "== $1: ${rps} requests/s; socket errors: ${errors:-none}; non-2xx: ${non2xx:-0}"
  grep -A4 'Latency Distribution' <<< "$2" | sed 's/^/   /'
}

echo "-- warm plans by mesh_id, $connections connections, $duration"
warm=$(wrk -t2 -c"$connections" -d"$duration" --timeout 10s --latency -s "$work/warm.lua" "$url/v1/plan")
echo "$warm"
echo "-- warm plans by mesh_id, new pads each request, $connections connections, $duration"
varied=$(wrk -t2 -c"$connections" -d"$duration" --timeout 10s --latency -s "$work/varied.lua" "$url/v1/plan")
echo "$varied"
echo "-- warm plans by mesh_id, a new table height each request, $connections connections, $duration"
tables=$(wrk -t2 -c"$connections" -d"$duration" --timeout 10s --latency -s "$work/tables.lua" "$url/v1/plan")
echo "$tables"
echo "-- warm plans by mesh_id, new fingers (same pads) each request, $connections connections, $duration"
fingers=$(wrk -t2 -c"$connections" -d"$duration" --timeout 10s --latency -s "$work/fingers.lua" "$url/v1/plan")
echo "$fingers"
echo "-- cold segment+plan (raw STL, new meshes), $cold_connections connections, $duration"
cold=$(wrk -t2 -c"$cold_connections" -d"$duration" --timeout 30s --latency -s "$work/cold.lua" "$url/v1/plan")
echo "$cold"
echo "-- the HTTP layer alone: GET /healthz, $connections connections, 5s"
health=$(wrk -t2 -c"$connections" -d5s --latency "$url/healthz")

echo
report "warm plans (the same request)" "$warm"
report "warm plans (new pads each)" "$varied"
report "warm plans (a new table height each)" "$tables"
report "warm plans (new fingers, same pads, each)" "$fingers"
report "cold segment+plan" "$cold"
report "GET /healthz" "$health"
curl -s "$url/metrics" | grep -E '^quadgrasp_(segmentations_total|cache_hits_total|cache_misses_total|cache_bytes|cache_evictions) '
echo "server peak RSS: $(grep VmHWM /proc/$server_pid/status | awk '{print $2/1024 " MiB"}')"
echo "machine before: $capacity_before"
echo "machine after:  $(capacity)"
