#!/usr/bin/env bash
# What the shared store (--store, issue 14) costs and saves, measured over HTTP with wrk
# against a real redis-server. Starts on free loopback ports a redis-server and three
# replicas on it:
#   A  an ordinary replica: receives the mesh (import, segment, write to the store);
#   B  --cache-bytes 0: keeps nothing, so every plan by id reads the mesh and its
#      segmentation from the store and builds the planning structures again;
#   C  an ordinary replica that has never seen the mesh: its first plan by id is what
#      a replica pays for a mesh another one received.
# and prints: the cold segmentation on A, C's first plan by id, wrk plans by id on A (local
# memory) and on B (the store every request), the store's own call times (/metrics) and the
# Redis memory each mesh takes. Run it by hand; the figures go to the README.
#
#   tests/bench/store_load.sh [BUILD_DIR] [MESH.stl]   (defaults: build, the shipped bottle)
#   env: CONNECTIONS=4 DURATION=10s
set -euo pipefail
build=${1:-build}
mesh=${2:-$(dirname "$0")/../../clients/meshes/pet_bottle.stl}
bin="$build/bin/quadgrasp"
[ -x "$bin" ] || { echo "no $bin: build the quadgrasp target first" >&2; exit 1; }
command -v wrk > /dev/null || { echo "wrk is not installed (apt-get install wrk)" >&2; exit 1; }
command -v redis-server > /dev/null || { echo "redis-server is not installed" >&2; exit 1; }
connections=${CONNECTIONS:-4}
duration=${DURATION:-10s}
work=$(mktemp -d)
pids=()
cleanup() {
  for p in "${pids[@]}"; do kill "$p" 2> /dev/null || true; done
  wait 2> /dev/null || true
  rm -rf "$work"
}
trap cleanup EXIT

redis_port=$(python3 -c 'import socket; s=socket.socket(); s.bind(("127.0.0.1",0)); print(s.getsockname()[1])')
redis-server --port "$redis_port" --bind 127.0.0.1 --save "" --appendonly no --dir "$work" > "$work/redis.log" 2>&1 &
pids+=($!)
for _ in $(seq 100); do redis-cli -p "$redis_port" ping > /dev/null 2>&1 && break; sleep 0.05; done

start() {  # start NAME FLAGS...: sets port_NAME
  local name=$1
  shift
  "$bin" serve --listen 127.0.0.1:0 --store "redis://127.0.0.1:$redis_port" --replica-name "$name" "$@" 2> "$work/$name.log" &
  pids+=($!)
  local p=
  for _ in $(seq 100); do
    p=$(sed -n 's/.*"event":"listening".*"port":\([0-9]*\).*/\1/p' "$work/$name.log" | head -1)
    [ -n "$p" ] && break
    sleep 0.05
  done
  [ -n "$p" ] || { cat "$work/$name.log" >&2; exit 1; }
  eval "port_$name=$p"
}
start A
start B --cache-bytes 0
start C
echo "replicas A :$port_A, B :$port_B (--cache-bytes 0), C :$port_C; redis :$redis_port; $(nproc) cores: $(grep -m1 'model name' /proc/cpuinfo | cut -d: -f2 | xargs)"

timing() { python3 -c "import json,sys; d=json.load(open(sys.argv[1])); print(d['timing_ms'], 'faces' in d and d['faces'] or '')" "$1"; }
curl -s -o "$work/seg.json" -H 'Content-Type: model/stl' --data-binary @"$mesh" "http://127.0.0.1:$port_A/v1/segment"
mesh_id=$(python3 -c "import json,sys; print(json.load(open(sys.argv[1]))['mesh_id'])" "$work/seg.json")
echo "A: cold segment of $(basename "$mesh"): timing_ms $(timing "$work/seg.json")"
body="{\"mesh_id\":\"$mesh_id\"}"
curl -s -o "$work/c.json" -H 'Content-Type: application/json' -d "$body" "http://127.0.0.1:$port_C/v1/plan"
echo "C: first plan by id (mesh and segmentation from the store): timing_ms $(timing "$work/c.json")"
curl -s -o "$work/c2.json" -H 'Content-Type: application/json' -d "$body" "http://127.0.0.1:$port_C/v1/plan"
echo "C: second plan by id (its own memory): timing_ms $(timing "$work/c2.json")"
for key in mesh seg; do
  k=$(redis-cli -p "$redis_port" --scan --pattern "quadgrasp:$key:$mesh_id*" | head -1)
  echo "redis: $key value $(redis-cli -p "$redis_port" strlen "$k") B, MEMORY USAGE $(redis-cli -p "$redis_port" memory usage "$k") B"
done

cat > "$work/plan.lua" << LUA
wrk.method = "POST"
wrk.body = '{"mesh_id":"$mesh_id","max_grasps":3}'
wrk.headers["Content-Type"] = "application/json"
LUA
for r in A B; do
  eval "p=\$port_$r"
  out=$(wrk -t 2 -c "$connections" -d "$duration" --latency -s "$work/plan.lua" "http://127.0.0.1:$p/v1/plan")
  echo "== $r: $(grep 'Requests/sec' <<< "$out" | awk '{print $2}') plans/s by id; non-2xx: $(grep 'Non-2xx' <<< "$out" | awk '{print $NF}' || echo 0); socket errors: $(grep 'Socket errors' <<< "$out" | sed 's/.*errors: //' || echo none)"
  grep -A4 'Latency Distribution' <<< "$out" | sed 's/^/   /'
done
echo "store calls on B (/metrics: count, mean ms):"
curl -s "http://127.0.0.1:$port_B/metrics" | python3 -c '
import re, sys
text = sys.stdin.read()
for op in sorted(set(re.findall(r"quadgrasp_store_operation_seconds_count\{op=\"(\w+)\"\}", text))):
    n = float(re.search(r"quadgrasp_store_operation_seconds_count\{op=\"%s\"\} (\S+)" % op, text).group(1))
    s = float(re.search(r"quadgrasp_store_operation_seconds_sum\{op=\"%s\"\} (\S+)" % op, text).group(1))
    print("   %-18s %7d  %.3f ms" % (op, n, 1000 * s / n))
'
echo "store calls on A:"
curl -s "http://127.0.0.1:$port_A/metrics" | grep -E 'quadgrasp_store_operation_seconds_(sum|count)' | sed 's/^/   /'
